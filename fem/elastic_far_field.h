#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/generic_linear_algebra.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>

#include <mpi.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "canonical_direct_solver.h"

namespace cairn::fem
{
  /// The one place where the linear-algebra backend is chosen.
  namespace LA = dealii::LinearAlgebraPETSc;

  /// Outer boundary condition of the far-field box.
  enum class OuterBoundary
  {
    traction, ///< in-situ tractions held (no change during excavation)
    rollers,  ///< zero normal displacement, in-situ shear traction held
    kirsch    ///< tractions of the Kirsch field (verification only)
  };

  /// Linear solver: CG with BoomerAMG, or a MUMPS Cholesky factorization
  /// kept for all right-hand sides.
  enum class SolverMethod
  {
    cg_amg,
    direct
  };

  /**
   * @brief Every input of the elastic far field, read from a ParameterHandler.
   *
   * User convention: stresses are compression positive, in Pa; the angle of
   * sigma1 is measured counter-clockwise from the horizontal (x) axis, in
   * degrees. Internally the continuum convention (tension positive) is used.
   */
  struct ElasticFarFieldParameters
  {
    // Geometry
    double hole_radius = 13.; ///< a [m], hole centred at the origin
    double box_width   = 70.; ///< [m], box centred at the origin
    double box_height  = 70.; ///< [m]

    /// Overlap band with a particle zone (coupling/): if band_outer > hole_radius, the hole
    /// is the band's inner edge, the stiffness and the in-situ stress are weighted by
    /// alpha(r) = (r - hole_radius) / (band_outer - hole_radius) clipped to [0, 1], the hole
    /// carries no traction, and the right-hand side is the weighted in-situ body force
    /// int (sigma_0 grad alpha) . v. Set by the coupling, not read from a parameter file.
    double band_outer = 0.;
    /// With tractions on the whole boundary: remove the rigid motion after a solve (zero mean
    /// displacement and rotation over the box); false keeps the pinned corners' solution (a
    /// coarse model of a coupled far field, which is pinned the same way).
    bool remove_rigid_motion = true;
    /// With tractions on the whole boundary: pin the bottom-left corner (x, y) and the
    /// bottom-right one (y) against rigid motion (statically determinate: the reactions of a
    /// self-equilibrated load vanish). false: no pins; the point springs (ties) must then hold
    /// the body (set them before setup()), and a rigid motion of what they tie to moves the
    /// far field along without force (coupling_rigid scene).
    bool pin_corners = true;

    // Material (plane strain)
    double youngs_modulus = 10.e9; ///< E [Pa]
    double poisson_ratio  = 0.25;  ///< nu, in (-1, 0.5)

    // In-situ stress, compression positive
    double        sigma1         = 20.e6; ///< major principal stress [Pa]
    double        sigma3         = 10.e6; ///< minor principal stress [Pa]
    double        sigma1_angle   = 0.;    ///< from horizontal [deg]
    OuterBoundary outer_boundary = OuterBoundary::traction;

    // Excavation: the hole traction is released by lambda_k =
    // final_relaxation * k / n_stages, k = 1..n_stages.
    double       final_relaxation = 1.;
    unsigned int n_stages         = 1;

    // Mesh
    unsigned int degree             = 2;  ///< FE and mapping degree (1, 2)
    unsigned int cells_around_hole  = 32; ///< multiple of 8
    double       radial_ratio       = 0.; ///< ring growth; 0: square cells
    unsigned int global_refinements = 0;

    // Solver
    SolverMethod solver_method      = SolverMethod::cg_amg;
    double       relative_tolerance = 1.e-10;
    /// How the case file names the solver settings (for the error of a failed solve).
    struct
    {
      std::string method         = "Solver/method";
      std::string max_iterations = "Solver/max iterations";
    } parameter_names;
    unsigned int max_iterations       = 5000;
    double       amg_strong_threshold = 0.5;
    std::string  amg_options; ///< extra PETSc options, e.g. hypre settings

    // Output
    bool write_vtu = true;
    bool write_csv = true;

    /// Declares the subsections Geometry, Material, In-situ stress,
    /// Excavation, Mesh, Solver, Output.
    static void
    declare(dealii::ParameterHandler &prm);
    /// Reads what declare() declared and calls validate().
    void
    parse(dealii::ParameterHandler &prm);
    /// Throws std::invalid_argument("<Subsection/name>: ...") on bad input.
    void
    validate() const;

    double
    lame_lambda() const;
    double
    shear_modulus() const;
    /// In-situ stress tensor, tension positive.
    dealii::SymmetricTensor<2, 2>
    in_situ_stress() const;
  };

  /// Parses "traction" | "rollers" | "kirsch"; throws std::invalid_argument.
  OuterBoundary
  parse_outer_boundary(const std::string &name);

  /// Iterations and wall time of one linear solve.
  /// A linear solve of the far field failed (CG did not converge, the factorization broke
  /// down); the message is one line naming the parameters to look at.
  class SolveError : public std::runtime_error
  {
  public:
    explicit SolveError(const std::string &what)
      : std::runtime_error(what)
    {}
  };

  struct SolveStats
  {
    unsigned int iterations = 0;
    double       seconds    = 0.;
  };

  /// L2 errors over a region, and the L2 norms of the reference there.
  struct FieldErrors
  {
    double displacement      = 0.; ///< ||u_h - u||_L2 [m^2... m * m]
    double displacement_norm = 0.;
    double stress            = 0.; ///< ||sigma_h - sigma||_L2 (Frobenius) [Pa m]
    double stress_norm       = 0.; ///< ||sigma - sigma_0||_L2: excavation change
  };

  /**
   * @brief Plane-strain linear elastic rock mass around a circular hole in a
   * rectangular box, with an in-situ stress and a staged excavation.
   *
   * The unknown u is the displacement caused by the excavation; the total
   * stress is sigma_0 + C : eps(u). Weak form (REFERENCE.md 4.1 / 4.3):
   *   int C eps(u) : eps(v) = -lambda int_hole (sigma_0 n) . v
   *                          [+ lambda int_outer ((sigma_K - sigma_0) n) . v]
   * with n the outward normal of the rock, lambda the relaxation factor, the
   * bracket only for OuterBoundary::kirsch. With tractions on the whole
   * boundary the rigid motion is fixed by pinning two box corners (the load
   * is self-equilibrated) and then removed so that u has zero mean and zero
   * mean rotation over the box.
   *
   * Boundary ids: 0 hole, 1 left, 2 right, 3 bottom, 4 top.
   */
  template <int dim>
  class ElasticFarField
  {
  public:
    ElasticFarField(MPI_Comm                         comm,
                    const ElasticFarFieldParameters &prm,
                    std::ostream                    &out = std::cout);

    /// Mesh, dofs, constraints, sparsity pattern.
    void
    setup();
    /// Stiffness matrix, the unit-release right-hand side, the preconditioner
    /// (or the factorization).
    void
    assemble();
    /// Solves for relaxation factor lambda (the solution scales with it).
    SolveStats
    solve(double lambda = 1.);
    /**
     * @brief Re-solve path: same matrix and preconditioner, new right-hand
     * side. `solution` is an owned (non-ghosted) vector; rigid motion is
     * removed as in solve() when the boundary is traction-only.
     */
    SolveStats
    solve(const LA::MPI::Vector &rhs, LA::MPI::Vector &solution);
    /// Excavation in n_stages stages; calls output_results() per stage.
    void
    run_excavation(const std::string &output_dir);

    /// The right-hand side of unit relaxation (with a band: the weighted in-situ body force).
    const LA::MPI::Vector &
    unit_rhs() const
    {
      return unit_rhs_;
    }
    /// An owned, zeroed right-hand side vector.
    LA::MPI::Vector
    make_rhs() const;
    /// Adds point forces [N per m thickness] at points to rhs. Collective;
    /// each rank passes its own points (any rank may own them).
    void
    add_point_forces(const std::vector<dealii::Point<dim>>     &points,
                     const std::vector<dealii::Tensor<1, dim>> &forces,
                     LA::MPI::Vector                           &rhs) const;
    /**
     * @brief Springs of stiffness k [N/m per m thickness] tying the field at points to
     * anchors: adds sum_p k_p N(x_p)^T N(x_p) to the matrix (call before assemble()). The
     * anchors enter as point forces k_p d_p (add_point_forces). Collective; each rank passes
     * its own points. With springs the rigid motion is not removed after a solve.
     */
    void
    set_point_springs(const std::vector<dealii::Point<dim>> &points,
                      const std::vector<double>             &stiffness);
    /// The blending weight of the continuum at x (1 without a band).
    double
    band_weight(const dealii::Point<dim> &x) const;
    /// Makes `solution` the active displacement field (e.g. from solve()).
    void
    set_solution(const LA::MPI::Vector &solution);
    /// Interpolates a displacement field (dim components) as the solution.
    void
    set_solution(const dealii::Function<dim> &displacement);
    /// Nodal interpolant of a field with dim components (owned vector).
    LA::MPI::Vector
    interpolate(const dealii::Function<dim> &field) const;

    /// Displacement at arbitrary points. Collective; each rank passes its own
    /// points; throws std::invalid_argument if a point is outside the mesh.
    std::vector<dealii::Tensor<1, dim>>
    evaluate_displacement(const std::vector<dealii::Point<dim>> &points) const;
    /// Total stress (tension positive) at arbitrary points, averaged over the
    /// cells that share a point on a cell boundary. Collective.
    std::vector<dealii::SymmetricTensor<2, dim>>
    evaluate_stress(const std::vector<dealii::Point<dim>> &points) const;

    /// L2 errors of u and the total stress against references, over the
    /// points where `inside` is true.
    FieldErrors
    compute_errors(
      const std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &)>          &u_exact,
      const std::function<dealii::SymmetricTensor<2, dim>(const dealii::Point<dim> &)> &sigma_exact,
      const std::function<bool(const dealii::Point<dim> &)> &inside) const;

    /// Writes <dir>/far_field_<stage>.pvtu and appends to the .pvd record.
    void
    output_results(const std::string &dir, unsigned int stage, double relaxation);
    /// CSV of stresses (compression positive) and displacement along the hole
    /// wall, one row per hole-face support point: theta, r, sigma_r,
    /// sigma_theta, tau_rtheta, u_r, u_theta. Written by rank 0.
    void
    write_hole_csv(const std::string &file) const;

    dealii::types::global_dof_index
    n_dofs() const;
    unsigned int
    n_active_cells() const;
    const SolveStats &
    last_solve() const
    {
      return last_solve_;
    }
    double
    preconditioner_seconds() const
    {
      return preconditioner_seconds_;
    }
    dealii::TimerOutput &
    timer()
    {
      return timer_;
    }
    const ElasticFarFieldParameters &
    parameters() const
    {
      return prm_;
    }

  private:
    void
    make_mesh();
    void
    remove_rigid_motion(LA::MPI::Vector &owned) const;
    dealii::SymmetricTensor<2, dim>
    stress_change(const dealii::Tensor<2, dim> &grad_u) const;

    MPI_Comm                        comm_;
    const ElasticFarFieldParameters prm_;
    dealii::ConditionalOStream      pcout_;
    mutable dealii::TimerOutput     timer_;

    dealii::parallel::distributed::Triangulation<dim> triangulation_;
    dealii::MappingQCache<dim>                        mapping_;
    dealii::FESystem<dim>                             fe_;
    dealii::DoFHandler<dim>                           dof_handler_;
    dealii::IndexSet                                  locally_owned_;
    dealii::IndexSet                                  locally_relevant_;
    dealii::AffineConstraints<double>                 constraints_;

    LA::MPI::SparseMatrix                     system_matrix_;
    LA::MPI::Vector                           unit_rhs_; ///< lambda = 1
    LA::MPI::Vector                           solution_; ///< ghosted
    std::unique_ptr<LA::MPI::PreconditionAMG> preconditioner_;
    /// Solver/method = direct: assembly and solve in a rank-independent order (the same
    /// bits on any rank count and on every run).
    std::unique_ptr<CanonicalDirectSolver> direct_;

    dealii::SymmetricTensor<2, dim> sigma0_; ///< tension positive
    double                          lame_lambda_;
    double                          mu_;

    mutable std::unique_ptr<dealii::Utilities::MPI::RemotePointEvaluation<dim>> rpe_;
    mutable std::vector<dealii::Point<dim>>                                     rpe_points_;
    mutable std::unique_ptr<dealii::Utilities::MPI::RemotePointEvaluation<dim>>
                                            force_rpe_; ///< add_point_forces' unique mapping
    mutable std::vector<dealii::Point<dim>> force_rpe_points_;
    /// (Re)builds rpe_ for `points` if any rank's points changed; throws if one is outside.
    void
    prepare_evaluation(const std::vector<dealii::Point<dim>> &points, const char *caller) const;

    std::vector<dealii::Point<dim>>             spring_points_;
    std::vector<double>                         spring_k_;
    bool                                        springs_ = false;
    SolveStats                                  last_solve_;
    double                                      preconditioner_seconds_ = 0.;
    std::vector<std::pair<double, std::string>> pvd_records_;
  };
} // namespace cairn::fem
