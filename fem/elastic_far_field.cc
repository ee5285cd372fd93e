#include "elastic_far_field.h"

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <petscsys.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "dem/lab/moduli.h"
#include "kirsch.h"
#include "owned_values.h"

namespace cairn::fem
{
  using namespace dealii;

  namespace
  {
    constexpr double pi = 3.14159265358979323846;

    const std::string direct_failure =
      "far field: the direct solve (MUMPS) failed: the stiffness matrix is singular or "
      "indefinite (check Material/Young's modulus > 0, Poisson's ratio < 0.5 and that the "
      "boundary holds the body)";

    [[noreturn]] void
    input_error(const std::string &path, const std::string &what)
    {
      throw std::invalid_argument(path + ": " + what);
    }

    std::string
    num(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }
  } // namespace

  // ------------------------------------------------------------ parameters

  OuterBoundary
  parse_outer_boundary(const std::string &name)
  {
    if (name == "traction")
      return OuterBoundary::traction;
    if (name == "rollers")
      return OuterBoundary::rollers;
    if (name == "kirsch")
      return OuterBoundary::kirsch;
    input_error("In-situ stress/outer boundary",
                "unknown boundary type '" + name + "' (expected traction, rollers or kirsch)");
  }

  void
  ElasticFarFieldParameters::declare(ParameterHandler &prm)
  {
    const ElasticFarFieldParameters d;
    prm.enter_subsection("Geometry");
    prm.declare_entry("hole radius",
                      num(d.hole_radius),
                      Patterns::Double(),
                      "Radius a of the circular hole, centred at the origin [m]");
    prm.declare_entry("box width",
                      num(d.box_width),
                      Patterns::Double(),
                      "Width of the rectangular far-field box [m]");
    prm.declare_entry("box height",
                      num(d.box_height),
                      Patterns::Double(),
                      "Height of the rectangular far-field box [m]");
    prm.leave_subsection();

    prm.enter_subsection("Material");
    prm.declare_entry("Young's modulus",
                      num(d.youngs_modulus),
                      Patterns::Double(),
                      "Plane-strain Young's modulus E [Pa]");
    prm.declare_entry("Poisson's ratio",
                      num(d.poisson_ratio),
                      Patterns::Double(),
                      "Poisson's ratio nu, in (-1, 0.5)");
    prm.declare_entry("moduli",
                      "plane strain",
                      Patterns::Anything(),
                      "plane strain: E, nu are 3D moduli used in plane strain; "
                      "2D assembly: E, nu are measured on a 2D particle "
                      "assembly and converted (REFERENCE.md 3.4)");
    prm.leave_subsection();

    prm.enter_subsection("In-situ stress");
    prm.declare_entry("sigma1",
                      num(d.sigma1),
                      Patterns::Double(),
                      "Major principal in-situ stress, compression positive "
                      "[Pa]");
    prm.declare_entry("sigma3",
                      num(d.sigma3),
                      Patterns::Double(),
                      "Minor principal in-situ stress, compression positive "
                      "[Pa]");
    prm.declare_entry("sigma1 angle",
                      num(d.sigma1_angle),
                      Patterns::Double(),
                      "Direction of sigma1, counter-clockwise from horizontal "
                      "[deg]");
    prm.declare_entry("outer boundary",
                      "traction",
                      Patterns::Anything(),
                      "traction (in-situ tractions held) | rollers (zero "
                      "normal displacement) | kirsch (tractions of the Kirsch "
                      "field: verification only)");
    prm.leave_subsection();

    prm.enter_subsection("Excavation");
    prm.declare_entry("final relaxation",
                      num(d.final_relaxation),
                      Patterns::Double(),
                      "Fraction of the in-situ hole traction released at the "
                      "last stage, in [0, 1]");
    prm.declare_entry("stages",
                      num(d.n_stages),
                      Patterns::Integer(),
                      "Number of stages; stage k releases final relaxation * "
                      "k / stages");
    prm.leave_subsection();

    prm.enter_subsection("Mesh");
    prm.declare_entry("degree",
                      num(d.degree),
                      Patterns::Integer(),
                      "Degree of the FE_Q elements and of the mapping (1, 2)");
    prm.declare_entry("cells around hole",
                      num(d.cells_around_hole),
                      Patterns::Integer(),
                      "Coarse cells around the hole, a multiple of 8");
    prm.declare_entry("radial ratio",
                      num(d.radial_ratio),
                      Patterns::Double(),
                      "Growth ratio of the coarse rings (> 1); 0: chosen so "
                      "that cells at the hole are square");
    prm.declare_entry("global refinements",
                      num(d.global_refinements),
                      Patterns::Integer(),
                      "Global refinements of the coarse "
                      "graded mesh");
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    prm.declare_entry("method",
                      "cg amg",
                      Patterns::Anything(),
                      "cg amg: CG with BoomerAMG (hypre), preconditioner kept "
                      "for re-solves; direct: MUMPS Cholesky factorization "
                      "kept for re-solves");
    prm.declare_entry("relative tolerance",
                      num(d.relative_tolerance),
                      Patterns::Double(),
                      "CG stops at this residual relative to the rhs");
    prm.declare_entry("max iterations",
                      num(d.max_iterations),
                      Patterns::Integer(),
                      "CG iteration limit");
    prm.declare_entry("amg strong threshold",
                      num(d.amg_strong_threshold),
                      Patterns::Double(),
                      "BoomerAMG strong threshold");
    prm.declare_entry("amg options",
                      d.amg_options,
                      Patterns::Anything(),
                      "Extra PETSc options for BoomerAMG, e.g. "
                      "-pc_hypre_boomeramg_interp_type ext+i");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("write vtu",
                      d.write_vtu ? "true" : "false",
                      Patterns::Bool(),
                      "Write .pvtu/.pvd per stage");
    prm.declare_entry("write csv",
                      d.write_csv ? "true" : "false",
                      Patterns::Bool(),
                      "Write hole_wall.csv at the last stage");
    prm.leave_subsection();
  }

  void
  ElasticFarFieldParameters::parse(ParameterHandler &prm)
  {
    auto get_int = [&](const std::string &path, const std::string &name) {
      const long v = prm.get_integer(name);
      if (v < 0)
        input_error(path + "/" + name, "must be non-negative, got " + std::to_string(v));
      return static_cast<unsigned int>(v);
    };

    prm.enter_subsection("Geometry");
    hole_radius = prm.get_double("hole radius");
    box_width   = prm.get_double("box width");
    box_height  = prm.get_double("box height");
    prm.leave_subsection();

    prm.enter_subsection("Material");
    youngs_modulus      = prm.get_double("Young's modulus");
    poisson_ratio       = prm.get_double("Poisson's ratio");
    const std::string m = prm.get("moduli");
    prm.leave_subsection();

    prm.enter_subsection("In-situ stress");
    sigma1         = prm.get_double("sigma1");
    sigma3         = prm.get_double("sigma3");
    sigma1_angle   = prm.get_double("sigma1 angle");
    outer_boundary = parse_outer_boundary(prm.get("outer boundary"));
    prm.leave_subsection();

    prm.enter_subsection("Excavation");
    final_relaxation = prm.get_double("final relaxation");
    n_stages         = get_int("Excavation", "stages");
    prm.leave_subsection();

    prm.enter_subsection("Mesh");
    degree             = get_int("Mesh", "degree");
    cells_around_hole  = get_int("Mesh", "cells around hole");
    radial_ratio       = prm.get_double("radial ratio");
    global_refinements = get_int("Mesh", "global refinements");
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    const std::string method = prm.get("method");
    if (method == "cg amg")
      solver_method = SolverMethod::cg_amg;
    else if (method == "direct")
      solver_method = SolverMethod::direct;
    else
      input_error("Solver/method", "unknown method '" + method + "' (expected cg amg or direct)");
    relative_tolerance   = prm.get_double("relative tolerance");
    max_iterations       = get_int("Solver", "max iterations");
    amg_strong_threshold = prm.get_double("amg strong threshold");
    amg_options          = prm.get("amg options");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    write_vtu = prm.get_bool("write vtu");
    write_csv = prm.get_bool("write csv");
    prm.leave_subsection();

    // 2D assembly moduli -> plane-strain moduli with the same lambda and mu,
    // REFERENCE.md 3.4: E = E_2D (1 + 2 nu_2D)/(1 + nu_2D)^2,
    // nu = nu_2D/(1 + nu_2D).
    if (m == "2D assembly")
      {
        const double nu2 = poisson_ratio;
        if (!(nu2 > -0.5 && nu2 < 1.))
          input_error("Material/Poisson's ratio",
                      "a 2D assembly ratio must be in (-0.5, 1), got " + num(nu2));
        const dem::Moduli ps = dem::plane_strain_moduli({youngs_modulus, poisson_ratio});
        youngs_modulus       = ps.youngs_modulus;
        poisson_ratio        = ps.poisson_ratio;
      }
    else if (m != "plane strain")
      input_error("Material/moduli",
                  "unknown value '" + m +
                    "' (expected plane strain or 2D "
                    "assembly)");
    validate();
  }

  void
  ElasticFarFieldParameters::validate() const
  {
    if (!(hole_radius > 0.))
      input_error("Geometry/hole radius", "must be positive, got " + num(hole_radius));
    if (!(box_width > 0.))
      input_error("Geometry/box width", "must be positive, got " + num(box_width));
    if (!(box_height > 0.))
      input_error("Geometry/box height", "must be positive, got " + num(box_height));
    if (!(1.2 * hole_radius < 0.5 * std::min(box_width, box_height)))
      input_error("Geometry/hole radius",
                  "the hole must fit in the box with a margin (1.2 a < "
                  "min(width, height)/2), got a = " +
                    num(hole_radius) + " in " + num(box_width) + " x " + num(box_height));
    if (band_outer != 0. &&
        !(band_outer > hole_radius && band_outer < 0.5 * std::min(box_width, box_height)))
      input_error("Coupling/band outer radius",
                  "must lie between the band's inner radius " + num(hole_radius) +
                    " and the box, got " + num(band_outer));
    if (!(youngs_modulus > 0.))
      input_error("Material/Young's modulus", "must be positive, got " + num(youngs_modulus));
    if (!(poisson_ratio > -1. && poisson_ratio < 0.5))
      input_error("Material/Poisson's ratio", "must be in (-1, 0.5), got " + num(poisson_ratio));
    if (sigma3 > sigma1)
      input_error("In-situ stress/sigma3",
                  "must not exceed sigma1 (" + num(sigma1) + "), got " + num(sigma3));
    if (!(final_relaxation >= 0. && final_relaxation <= 1.))
      input_error("Excavation/final relaxation", "must be in [0, 1], got " + num(final_relaxation));
    if (n_stages < 1)
      input_error("Excavation/stages", "must be at least 1, got 0");
    if (degree < 1 || degree > 4)
      input_error("Mesh/degree", "must be 1..4, got " + num(degree));
    if (cells_around_hole < 8 || cells_around_hole % 8 != 0)
      input_error("Mesh/cells around hole",
                  "must be a positive multiple of 8, got " + num(cells_around_hole));
    if (radial_ratio != 0. && !(radial_ratio > 1.))
      input_error("Mesh/radial ratio", "must be 0 (automatic) or > 1, got " + num(radial_ratio));
    if (!(relative_tolerance > 0. && relative_tolerance < 1.))
      input_error("Solver/relative tolerance", "must be in (0, 1), got " + num(relative_tolerance));
    if (max_iterations < 1)
      input_error("Solver/max iterations", "must be at least 1, got 0");
  }

  double
  ElasticFarFieldParameters::shear_modulus() const
  {
    return youngs_modulus / (2. * (1. + poisson_ratio));
  }

  double
  ElasticFarFieldParameters::lame_lambda() const
  {
    return youngs_modulus * poisson_ratio / ((1. + poisson_ratio) * (1. - 2. * poisson_ratio));
  }

  SymmetricTensor<2, 2>
  ElasticFarFieldParameters::in_situ_stress() const
  {
    KirschSolution k{
      hole_radius, sigma1, sigma3, sigma1_angle * pi / 180., shear_modulus(), poisson_ratio};
    return k.far_field_stress();
  }

  // ------------------------------------------------------------ the solver

  template <int dim>
  ElasticFarField<dim>::ElasticFarField(MPI_Comm                         comm,
                                        const ElasticFarFieldParameters &prm,
                                        std::ostream                    &out)
    : comm_(comm)
    , prm_(prm)
    , pcout_(out, Utilities::MPI::this_mpi_process(comm) == 0)
    // Rank-local timer: a timer on `comm` prints a multi-line deadlock warning when it is
    // destroyed while an exception (a guard, a failed solve) unwinds, burying the one-line
    // error.
    , timer_(MPI_COMM_SELF, pcout_, TimerOutput::never, TimerOutput::wall_times)
    , triangulation_(comm)
    , mapping_(prm.degree)
    , fe_(FE_Q<dim>(prm.degree), dim)
    , dof_handler_(triangulation_)
    , lame_lambda_(prm.lame_lambda())
    , mu_(prm.shear_modulus())
  {
    static_assert(dim == 2, "the holed-box far field is two-dimensional");
    prm_.validate();
    sigma0_ = prm_.in_situ_stress();
  }

  template <int dim>
  void
  ElasticFarField<dim>::make_mesh()
  {
    // Coarse mesh of rings around the hole: ring k at radius
    // r_k = a q^k (geometric grading toward the hole), n_theta cells around.
    // Ring vertices blend from the circle (near the hole) to the box (last
    // ring): x = (1 - w) r_k e(theta) + w (r_k / R) (W/2 s_x, H/2 s_y), with
    // s(theta) the ray point on the unit square, w = ((r_k - a)/(R - a))^2.
    const double       a  = prm_.hole_radius;
    const double       hw = 0.5 * prm_.box_width, hh = 0.5 * prm_.box_height;
    const double       R  = std::min(hw, hh);
    const unsigned int nt = prm_.cells_around_hole;
    const double       q0 = prm_.radial_ratio > 0. ? prm_.radial_ratio : 1. + 2. * pi / nt;
    const unsigned int m =
      std::max(1u, static_cast<unsigned int>(std::ceil(std::log(R / a) / std::log(q0) - 1e-9)));
    const double q = std::pow(R / a, 1. / m);

    std::vector<Point<dim>> vertices;
    vertices.reserve((m + 1) * nt);
    for (unsigned int k = 0; k <= m; ++k)
      {
        const double r = (k == m) ? R : a * std::pow(q, k);
        const double w = (k == m) ? 1. : std::pow((r - a) / (R - a), 2);
        for (unsigned int j = 0; j < nt; ++j)
          {
            const double th = 2. * pi * j / nt;
            const double c = std::cos(th), s = std::sin(th);
            const double sq = std::max(std::abs(c), std::abs(s));
            Point<dim>   x;
            x[0] = (1. - w) * r * c + w * (r / R) * hw * c / sq;
            x[1] = (1. - w) * r * s + w * (r / R) * hh * s / sq;
            if (k == m) // exact box corners and sides
              {
                if (std::abs(std::abs(c) - sq) < 1e-12)
                  x[0] = std::copysign(hw, c);
                if (std::abs(std::abs(s) - sq) < 1e-12)
                  x[1] = std::copysign(hh, s);
              }
            vertices.push_back(x);
          }
      }
    std::vector<CellData<dim>> cells;
    for (unsigned int k = 0; k < m; ++k)
      for (unsigned int j = 0; j < nt; ++j)
        {
          // x_ref along r, y_ref along theta: positive orientation.
          CellData<dim>      cell;
          const unsigned int j1 = (j + 1) % nt;
          cell.vertices[0]      = k * nt + j;
          cell.vertices[1]      = (k + 1) * nt + j;
          cell.vertices[2]      = k * nt + j1;
          cell.vertices[3]      = (k + 1) * nt + j1;
          cells.push_back(cell);
        }
    triangulation_.create_triangulation(vertices, cells, SubCellData());

    // Boundary ids (0 hole, 1 left, 2 right, 3 bottom, 4 top); manifolds:
    // polar on the hole, transfinite interpolation inside.
    triangulation_.set_all_manifold_ids(1);
    const double tol = 1e-8 * R;
    for (const auto &cell : triangulation_.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const Point<dim> c = face->center();
            if (std::abs(c[0] + hw) < tol)
              face->set_boundary_id(1);
            else if (std::abs(c[0] - hw) < tol)
              face->set_boundary_id(2);
            else if (std::abs(c[1] + hh) < tol)
              face->set_boundary_id(3);
            else if (std::abs(c[1] - hh) < tol)
              face->set_boundary_id(4);
            else
              {
                face->set_boundary_id(0);
                face->set_manifold_id(0);
              }
          }
    triangulation_.set_manifold(0, SphericalManifold<dim>(Point<dim>()));
    TransfiniteInterpolationManifold<dim> tfi;
    tfi.initialize(triangulation_);
    triangulation_.set_manifold(1, tfi);
    triangulation_.refine_global(prm_.global_refinements);
  }

  template <int dim>
  void
  ElasticFarField<dim>::setup()
  {
    TimerOutput::Scope t(timer_, "setup");
    make_mesh();
    // Support points of the mapping are computed once (the transfinite
    // manifold is expensive to query).
    mapping_.initialize(MappingQ<dim>(prm_.degree), triangulation_);

    dof_handler_.distribute_dofs(fe_);
    locally_owned_ = dof_handler_.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_);

    constraints_.clear();
    constraints_.reinit(locally_relevant_);
    DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
    if (prm_.outer_boundary == OuterBoundary::rollers)
      {
        const FEValuesExtractors::Scalar ux(0), uy(1);
        for (const types::boundary_id id : {1, 2})
          VectorTools::interpolate_boundary_values(mapping_,
                                                   dof_handler_,
                                                   id,
                                                   Functions::ZeroFunction<dim>(dim),
                                                   constraints_,
                                                   fe_.component_mask(ux));
        for (const types::boundary_id id : {3, 4})
          VectorTools::interpolate_boundary_values(mapping_,
                                                   dof_handler_,
                                                   id,
                                                   Functions::ZeroFunction<dim>(dim),
                                                   constraints_,
                                                   fe_.component_mask(uy));
      }
    else if (prm_.pin_corners)
      {
        // Statically determinate support against rigid motion: the
        // bottom-left corner in x and y, the bottom-right corner in y. The
        // load is self-equilibrated, so the reactions vanish.
        const double     hw = 0.5 * prm_.box_width, hh = 0.5 * prm_.box_height;
        const Point<dim> bl(-hw, -hh), br(hw, -hh);
        const double     tol = 1e-8 * std::max(hw, hh);
        for (const auto &cell : dof_handler_.active_cell_iterators())
          if (!cell->is_artificial())
            for (const unsigned int v : cell->vertex_indices())
              {
                const Point<dim>         &x = cell->vertex(v);
                std::vector<unsigned int> comps;
                if (x.distance(bl) < tol)
                  comps = {0, 1};
                else if (x.distance(br) < tol)
                  comps = {1};
                for (const unsigned int c : comps)
                  {
                    const auto i = cell->vertex_dof_index(v, c);
                    if (!constraints_.is_constrained(i))
                      constraints_.add_line(i);
                  }
              }
      }
    constraints_.close();

    preconditioner_.reset();
    direct_.reset();
    if (prm_.solver_method == SolverMethod::direct)
      {
        // The rank-independent numbering of the direct solve: the owned cells by CellId,
        // the constrained dofs (all of the form u_i = 0 here: pins, rollers, no hanging
        // nodes on a globally refined mesh).
        std::vector<CanonicalDirectSolver::CellKey>   cells;
        std::vector<CanonicalDirectSolver::size_type> cell_dofs, fixed;
        std::vector<types::global_dof_index>          dofs(fe_.n_dofs_per_cell());
        for (const auto &cell : dof_handler_.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cells.push_back(cell->id().template to_binary<dim>());
              cell->get_dof_indices(dofs);
              cell_dofs.insert(cell_dofs.end(), dofs.begin(), dofs.end());
            }
        for (const types::global_dof_index i : locally_relevant_)
          if (constraints_.is_constrained(i))
            {
              const auto *entries = constraints_.get_constraint_entries(i);
              AssertThrow((entries == nullptr || entries->empty()) &&
                            constraints_.get_inhomogeneity(i) == 0.,
                          ExcMessage("far field: the direct solve supports only "
                                     "constraints u_i = 0"));
              fixed.push_back(i);
            }
        direct_ = std::make_unique<CanonicalDirectSolver>(comm_);
        direct_->reinit(
          cells, cell_dofs, fe_.n_dofs_per_cell(), dof_handler_.n_dofs(), locally_owned_, fixed);
      }
    else
      {
        DynamicSparsityPattern dsp(locally_relevant_);
        DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
        SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_, comm_, locally_relevant_);
        system_matrix_.reinit(locally_owned_, locally_owned_, dsp, comm_);
      }
    unit_rhs_.reinit(locally_owned_, comm_);
    solution_.reinit(locally_owned_, locally_relevant_, comm_);
    rpe_.reset();

    pcout_ << "far field: " << triangulation_.n_global_active_cells() << " cells, "
           << dof_handler_.n_dofs() << " dofs, Q" << prm_.degree << ", "
           << Utilities::MPI::n_mpi_processes(comm_) << " rank(s)" << std::endl;
  }

  template <int dim>
  SymmetricTensor<2, dim>
  ElasticFarField<dim>::stress_change(const Tensor<2, dim> &grad_u) const
  {
    // Hooke's law, plane strain: sigma = lambda tr(eps) I + 2 mu eps.
    const SymmetricTensor<2, dim> eps = symmetrize(grad_u);
    return lame_lambda_ * trace(eps) * unit_symmetric_tensor<dim>() + 2. * mu_ * eps;
  }

  template <int dim>
  void
  ElasticFarField<dim>::assemble()
  {
    TimerOutput::Scope t(timer_, "assemble");
    AssertThrow(prm_.pin_corners || springs_ || prm_.outer_boundary == OuterBoundary::rollers,
                ExcMessage("far field: without corner pins and without point springs the "
                           "traction-loaded body is free to move (singular)"));
    // The direct solve gets every contribution as it is, summed in a rank-independent
    // order (CanonicalDirectSolver); CG-AMG assembles into the distributed matrix.
    const bool                                      direct = static_cast<bool>(direct_);
    std::vector<CanonicalDirectSolver::MatrixEntry> matrix_entries;
    std::vector<CanonicalDirectSolver::VectorEntry> rhs_entries;
    if (!direct)
      system_matrix_ = 0.;
    unit_rhs_ = 0.;

    const QGauss<dim>                    quad(prm_.degree + 1);
    const QGauss<dim - 1>                face_quad(prm_.degree + 1);
    FEValues<dim>                        fev(mapping_,
                      fe_,
                      quad,
                      update_values | update_gradients | update_quadrature_points |
                        update_JxW_values);
    const bool                           band = prm_.band_outer > prm_.hole_radius;
    FEFaceValues<dim>                    fefv(mapping_,
                           fe_,
                           face_quad,
                           update_values | update_quadrature_points | update_normal_vectors |
                             update_JxW_values);
    const FEValuesExtractors::Vector     u(0);
    const unsigned int                   n = fe_.n_dofs_per_cell();
    FullMatrix<double>                   cell_matrix(n, n);
    Vector<double>                       cell_rhs(n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<SymmetricTensor<2, dim>> eps(n);
    std::vector<double>                  div(n);

    const KirschSolution kirsch{prm_.hole_radius,
                                prm_.sigma1,
                                prm_.sigma3,
                                prm_.sigma1_angle * pi / 180.,
                                mu_,
                                prm_.poisson_ratio};

    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell_matrix = 0.;
          cell_rhs    = 0.;
          fev.reinit(cell);
          for (unsigned int qp = 0; qp < quad.size(); ++qp)
            {
              for (unsigned int i = 0; i < n; ++i)
                {
                  eps[i] = fev[u].symmetric_gradient(i, qp);
                  div[i] = fev[u].divergence(i, qp);
                }
              const Point<dim> &xq    = fev.quadrature_point(qp);
              const double      alpha = band_weight(xq);
              const double      jxw   = fev.JxW(qp);
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = 0; j <= i; ++j)
                  cell_matrix(i, j) +=
                    alpha * (lame_lambda_ * div[i] * div[j] + 2. * mu_ * (eps[i] * eps[j])) * jxw;
              if (band && alpha < 1.)
                {
                  // Weighted in-situ stress: the right-hand side is
                  // int_outer (sigma_0 n) . v - int alpha sigma_0 : eps(v); with
                  // alpha = 1 the two cancel (the unweighted in-situ state is in
                  // equilibrium), so only cells with alpha < 1 and the outer
                  // boundary's complement enter: - int (alpha - 1) sigma_0 : eps(v)
                  // = int (1 - alpha) sigma_0 : eps(v) - int_hole (sigma_0 n) . v
                  // (n out of the rock). Integrated with the stiffness' quadrature:
                  // alpha has a kink at band_outer inside cells, its gradient would
                  // jump there (a body force sigma_0 grad alpha is not integrated
                  // accurately by Gauss points; this form is).
                  for (unsigned int i = 0; i < n; ++i)
                    cell_rhs(i) += (1. - alpha) * (sigma0_ * eps[i]) * jxw;
                }
            }
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = i + 1; j < n; ++j)
              cell_matrix(i, j) = cell_matrix(j, i);

          for (const auto &face : cell->face_iterators())
            if (face->at_boundary() &&
                (face->boundary_id() == 0 || prm_.outer_boundary == OuterBoundary::kirsch))
              {
                fefv.reinit(cell, face);
                for (unsigned int qp = 0; qp < face_quad.size(); ++qp)
                  {
                    const Tensor<1, dim> &nrm = fefv.normal_vector(qp);
                    // Released hole traction (unit relaxation): minus the
                    // traction the excavated rock exerted, -sigma_0 n.
                    // Kirsch box: the traction change (sigma_K - sigma_0) n.
                    Tensor<1, dim> traction;
                    if (face->boundary_id() == 0)
                      traction = -(sigma0_ * nrm);
                    else
                      {
                        if constexpr (dim == 2)
                          traction = (kirsch.stress(fefv.quadrature_point(qp)) - sigma0_) * nrm;
                      }
                    for (unsigned int i = 0; i < n; ++i)
                      cell_rhs(i) += traction * fefv[u].value(i, qp) * fefv.JxW(qp);
                  }
              }
          cell->get_dof_indices(dofs);
          if (direct)
            for (unsigned int i = 0; i < n; ++i)
              {
                if (constraints_.is_constrained(dofs[i]))
                  continue;
                for (unsigned int j = 0; j < n; ++j)
                  if (!constraints_.is_constrained(dofs[j]))
                    matrix_entries.push_back({dofs[i], dofs[j], cell_matrix(i, j)});
                if (cell_rhs(i) != 0.)
                  rhs_entries.push_back({dofs[i], cell_rhs(i)});
              }
          else
            constraints_.distribute_local_to_global(
              cell_matrix, cell_rhs, dofs, system_matrix_, unit_rhs_);
        }
    if (direct)
      set_owned_values(unit_rhs_, direct_->sum(rhs_entries), false);
    else
      {
        system_matrix_.compress(VectorOperation::add);
        unit_rhs_.compress(VectorOperation::add);
      }

    if (springs_)
      {
        // Penalty springs: k N^T N at each point, on the one cell that owns it.
        Utilities::MPI::RemotePointEvaluation<dim> rpe(1e-6, true);
        rpe.reinit(spring_points_, triangulation_, mapping_);
        if (Utilities::MPI::min(rpe.all_points_found() ? 1 : 0, comm_) == 0)
          throw std::invalid_argument("set_point_springs: a point lies outside the far-field mesh");
        // n, cell_matrix and dofs: the cell loop's (the same element).
        std::vector<double> buffer;
        std::vector<double> phi(n);
        const auto          fn =
          [&](const ArrayView<const double>                                       &k,
              const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData &cell_data) {
            for (unsigned int c = 0; c < cell_data.cells.size(); ++c)
              {
                typename DoFHandler<dim>::active_cell_iterator cell(&triangulation_,
                                                                    cell_data.cells[c].first,
                                                                    cell_data.cells[c].second,
                                                                    &dof_handler_);
                cell_matrix = 0.;
                cell->get_dof_indices(dofs);
                for (unsigned int p = cell_data.reference_point_ptrs[c];
                     p < cell_data.reference_point_ptrs[c + 1];
                     ++p)
                  {
                    for (unsigned int i = 0; i < n; ++i)
                      phi[i] = fe_.shape_value(i, cell_data.reference_point_values[p]);
                    for (unsigned int i = 0; i < n; ++i)
                      for (unsigned int j = 0; j < n; ++j)
                        if (fe_.system_to_component_index(i).first ==
                            fe_.system_to_component_index(j).first)
                          {
                            // Direct: one contribution per point (the order of the points
                            // in a cell depends on the ranks that passed them).
                            if (!direct)
                              cell_matrix(i, j) += k[p] * phi[i] * phi[j];
                            else if (!constraints_.is_constrained(dofs[i]) &&
                                     !constraints_.is_constrained(dofs[j]))
                              matrix_entries.push_back({dofs[i], dofs[j], k[p] * phi[i] * phi[j]});
                          }
                  }
                if (!direct)
                  constraints_.distribute_local_to_global(cell_matrix, dofs, system_matrix_);
              }
          };
        rpe.template process_and_evaluate<double>(spring_k_, buffer, fn);
        if (!direct)
          system_matrix_.compress(VectorOperation::add);
      }

    Timer tp;
    if (prm_.solver_method == SolverMethod::cg_amg)
      {
        LA::MPI::PreconditionAMG::AdditionalData data;
        data.symmetric_operator = true;
        data.strong_threshold   = prm_.amg_strong_threshold;
        data.max_row_sum        = 0.9;
        if (!prm_.amg_options.empty())
          AssertThrow(PetscOptionsInsertString(nullptr, prm_.amg_options.c_str()) == 0,
                      ExcMessage("Solver/amg options: PETSc rejected '" + prm_.amg_options + "'"));
        preconditioner_ = std::make_unique<LA::MPI::PreconditionAMG>();
        preconditioner_->initialize(system_matrix_, data);
      }
    else if (!direct_->factorize(matrix_entries))
      throw SolveError(direct_failure);
    preconditioner_seconds_ = tp.wall_time();
  }

  template <int dim>
  LA::MPI::Vector
  ElasticFarField<dim>::make_rhs() const
  {
    LA::MPI::Vector v(locally_owned_, comm_);
    v = 0.;
    return v;
  }

  template <int dim>
  SolveStats
  ElasticFarField<dim>::solve(const double lambda)
  {
    LA::MPI::Vector rhs(unit_rhs_);
    rhs *= lambda;
    LA::MPI::Vector  x = make_rhs();
    const SolveStats s = solve(rhs, x);
    set_solution(x);
    return s;
  }

  template <int dim>
  SolveStats
  ElasticFarField<dim>::solve(const LA::MPI::Vector &rhs, LA::MPI::Vector &x)
  {
    AssertThrow(preconditioner_ || direct_, ExcMessage("call assemble() before solve()"));
    Timer       clock;
    SolveStats  stats;
    std::string failure;
    {
      // The failure is thrown after the timer's scope: leaving a TimerOutput section while
      // an exception unwinds prints a deadlock warning of several lines on every rank.
      TimerOutput::Scope t(timer_, "solve");
      const double       norm = rhs.l2_norm();
      x                       = 0.;
      if (norm > 0. && direct_)
        {
          std::vector<double> xo;
          if (direct_->solve(owned_values(rhs), xo))
            set_owned_values(x, xo, false);
          else
            failure = direct_failure;
          stats.iterations = 1;
        }
      else if (norm > 0.)
        {
          // PETSc's CG tests the preconditioned residual |P^-1 r|: make the
          // tolerance relative to |P^-1 b|.
          LA::MPI::Vector pb(rhs);
          preconditioner_->vmult(pb, rhs);
          SolverControl control(prm_.max_iterations, prm_.relative_tolerance * pb.l2_norm());
          LA::SolverCG  cg(control, comm_);
          try
            {
              cg.solve(system_matrix_, x, rhs, *preconditioner_);
            }
          catch (const SolverControl::NoConvergence &e)
            {
              std::ostringstream m;
              m.precision(3);
              m << "far field: CG with BoomerAMG did not converge: residual " << e.last_residual
                << " after " << e.last_step << " iterations, tolerance " << control.tolerance()
                << " (" << prm_.parameter_names.max_iterations << " = " << prm_.max_iterations
                << ", relative tolerance " << prm_.relative_tolerance
                << "; a slow solve means a stiffness contrast, flat cells or a nearly "
                   "incompressible material; "
                << prm_.parameter_names.method << " = direct avoids it)";
              failure = m.str();
            }
          stats.iterations = control.last_step();
        }
    }
    if (!failure.empty())
      throw SolveError(failure);
    constraints_.distribute(x);
    if (prm_.outer_boundary != OuterBoundary::rollers && !springs_ && prm_.remove_rigid_motion)
      remove_rigid_motion(x);
    stats.seconds = clock.wall_time();
    last_solve_   = stats;
    return stats;
  }

  template <int dim>
  void
  ElasticFarField<dim>::remove_rigid_motion(LA::MPI::Vector &x) const
  {
    // Least-squares rigid motion c + omega e_z x x over the box, removed:
    // [A 0 -Sy; 0 A Sx; -Sy Sx Srr] (cx, cy, omega) = (Ux, Uy, Urot).
    LA::MPI::Vector ghosted(locally_owned_, locally_relevant_, comm_);
    ghosted = x;
    const QGauss<dim>                quad(prm_.degree + 1);
    FEValues<dim>                    fev(mapping_,
                      fe_,
                      quad,
                      update_values | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    std::vector<Tensor<1, dim>>      uq(quad.size());
    std::vector<double>              s(7, 0.);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fev.reinit(cell);
          fev[u].get_function_values(ghosted, uq);
          for (unsigned int q = 0; q < quad.size(); ++q)
            {
              const Point<dim> &p = fev.quadrature_point(q);
              const double      w = fev.JxW(q);
              s[0] += w;
              s[1] += w * p[0];
              s[2] += w * p[1];
              s[3] += w * p.norm_square();
              s[4] += w * uq[q][0];
              s[5] += w * uq[q][1];
              s[6] += w * (p[0] * uq[q][1] - p[1] * uq[q][0]);
            }
        }
    Utilities::MPI::sum(s, comm_, s);
    FullMatrix<double> A(3, 3), Ainv(3, 3);
    A(0, 0) = s[0];
    A(0, 2) = A(2, 0) = -s[2];
    A(1, 1)           = s[0];
    A(1, 2) = A(2, 1) = s[1];
    A(2, 2)           = s[3];
    Ainv.invert(A);
    Vector<double> b(3), c(3);
    b(0) = s[4];
    b(1) = s[5];
    b(2) = s[6];
    Ainv.vmult(c, b);
    const double cx = c(0), cy = c(1), om = c(2);

    FunctionFromFunctionObjects<dim> rigid(
      {[cx, om](const Point<dim> &p) { return cx - om * p[1]; },
       [cy, om](const Point<dim> &p) { return cy + om * p[0]; }});
    LA::MPI::Vector r = make_rhs();
    VectorTools::interpolate(mapping_, dof_handler_, rigid, r);
    x -= r;
  }

  template <int dim>
  void
  ElasticFarField<dim>::set_solution(const LA::MPI::Vector &x)
  {
    solution_ = x;
  }

  template <int dim>
  void
  ElasticFarField<dim>::set_solution(const Function<dim> &displacement)
  {
    solution_ = interpolate(displacement);
  }

  template <int dim>
  LA::MPI::Vector
  ElasticFarField<dim>::interpolate(const Function<dim> &field) const
  {
    LA::MPI::Vector x = make_rhs();
    VectorTools::interpolate(mapping_, dof_handler_, field, x);
    return x;
  }

  template <int dim>
  void
  ElasticFarField<dim>::run_excavation(const std::string &output_dir)
  {
    const unsigned int n = prm_.n_stages;
    for (unsigned int k = 1; k <= n; ++k)
      {
        const double     lambda = prm_.final_relaxation * k / n;
        const SolveStats s      = solve(lambda);
        pcout_ << "stage " << k << "/" << n << ": relaxation " << lambda << ", " << s.iterations
               << " CG iterations, " << s.seconds << " s" << std::endl;
        if (prm_.write_vtu && !output_dir.empty())
          output_results(output_dir, k, lambda);
      }
    if (prm_.write_csv && !output_dir.empty())
      write_hole_csv(output_dir + "/hole_wall.csv");
  }

  template <int dim>
  void
  ElasticFarField<dim>::set_point_springs(const std::vector<Point<dim>> &points,
                                          const std::vector<double>     &stiffness)
  {
    AssertThrow(points.size() == stiffness.size(),
                ExcMessage("set_point_springs: one stiffness per point"));
    AssertThrow(prm_.pin_corners || prm_.outer_boundary == OuterBoundary::rollers ||
                  !dof_handler_.has_active_dofs(),
                ExcMessage("set_point_springs: without corner pins, set the springs before "
                           "setup()"));
    spring_points_ = points;
    spring_k_      = stiffness;
    springs_       = Utilities::MPI::max(points.empty() ? 0 : 1, comm_) == 1;
  }

  template <int dim>
  double
  ElasticFarField<dim>::band_weight(const Point<dim> &x) const
  {
    if (!(prm_.band_outer > prm_.hole_radius))
      return 1.;
    const double t = (x.norm() - prm_.hole_radius) / (prm_.band_outer - prm_.hole_radius);
    return std::min(1., std::max(0., t));
  }

  template <int dim>
  void
  ElasticFarField<dim>::add_point_forces(const std::vector<Point<dim>>     &points,
                                         const std::vector<Tensor<1, dim>> &forces,
                                         LA::MPI::Vector                   &rhs) const
  {
    AssertThrow(points.size() == forces.size(),
                ExcMessage("add_point_forces: one force per point"));
    // Unique mapping: a point on a cell boundary is given to one cell only. Kept while no
    // rank's points change (the coupling passes the same points at every exchange).
    const int changed = (!force_rpe_ || force_rpe_points_ != points) ? 1 : 0;
    if (Utilities::MPI::max(changed, comm_) == 1)
      {
        force_rpe_ = std::make_unique<Utilities::MPI::RemotePointEvaluation<dim>>(1e-6, true);
        force_rpe_->reinit(points, triangulation_, mapping_);
        force_rpe_points_ = points;
      }
    auto &rpe = *force_rpe_;
    if (Utilities::MPI::min(rpe.all_points_found() ? 1 : 0, comm_) == 0)
      throw std::invalid_argument("add_point_forces: a point lies outside the far-field mesh");

    const unsigned int                   n = fe_.n_dofs_per_cell();
    Vector<double>                       cell_rhs(n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<Tensor<1, dim>>          buffer;
    // Direct: one contribution per point and dof, summed in a rank-independent order.
    const bool                                      direct = static_cast<bool>(direct_);
    std::vector<CanonicalDirectSolver::VectorEntry> entries;
    const auto                                      fn =
      [&](const ArrayView<const Tensor<1, dim>>                               &values,
          const typename Utilities::MPI::RemotePointEvaluation<dim>::CellData &cell_data) {
        for (unsigned int c = 0; c < cell_data.cells.size(); ++c)
          {
            typename DoFHandler<dim>::active_cell_iterator cell(&triangulation_,
                                                                cell_data.cells[c].first,
                                                                cell_data.cells[c].second,
                                                                &dof_handler_);
            cell->get_dof_indices(dofs);
            cell_rhs = 0.;
            for (unsigned int p = cell_data.reference_point_ptrs[c];
                 p < cell_data.reference_point_ptrs[c + 1];
                 ++p)
              for (unsigned int i = 0; i < n; ++i)
                {
                  const unsigned int comp = fe_.system_to_component_index(i).first;
                  const double       v =
                    values[p][comp] * fe_.shape_value(i, cell_data.reference_point_values[p]);
                  if (!direct)
                    cell_rhs(i) += v;
                  else if (v != 0. && !constraints_.is_constrained(dofs[i]))
                    entries.push_back({dofs[i], v});
                }
            if (!direct)
              constraints_.distribute_local_to_global(cell_rhs, dofs, rhs);
          }
      };
    rpe.template process_and_evaluate<Tensor<1, dim>>(forces, buffer, fn);
    if (direct)
      set_owned_values(rhs, direct_->sum(entries), true);
    else
      rhs.compress(VectorOperation::add);
  }

  template <int dim>
  void
  ElasticFarField<dim>::prepare_evaluation(const std::vector<Point<dim>> &points,
                                           const char                    *caller) const
  {
    // The remote point evaluation is rebuilt only when some rank's points changed.
    const int changed = (!rpe_ || rpe_points_ != points) ? 1 : 0;
    if (Utilities::MPI::max(changed, comm_) == 1)
      {
        rpe_ = std::make_unique<Utilities::MPI::RemotePointEvaluation<dim>>();
        rpe_->reinit(points, triangulation_, mapping_);
        rpe_points_ = points;
      }
    if (Utilities::MPI::min(rpe_->all_points_found() ? 1 : 0, comm_) == 0)
      throw std::invalid_argument(std::string(caller) +
                                  ": a point lies outside the far-field mesh");
  }

  template <int dim>
  std::vector<Tensor<1, dim>>
  ElasticFarField<dim>::evaluate_displacement(const std::vector<Point<dim>> &points) const
  {
    TimerOutput::Scope t(timer_, "evaluate");
    prepare_evaluation(points, "evaluate_displacement");
    return VectorTools::point_values<dim>(*rpe_, dof_handler_, solution_);
  }

  template <int dim>
  std::vector<SymmetricTensor<2, dim>>
  ElasticFarField<dim>::evaluate_stress(const std::vector<Point<dim>> &points) const
  {
    TimerOutput::Scope t(timer_, "evaluate");
    prepare_evaluation(points, "evaluate_stress");
    const auto grads = VectorTools::point_gradients<dim>(*rpe_, dof_handler_, solution_);
    std::vector<SymmetricTensor<2, dim>> sigma(grads.size());
    for (unsigned int p = 0; p < grads.size(); ++p)
      {
        Tensor<2, dim> g;
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            g[i][j] = grads[p][i][j];
        sigma[p] = sigma0_ + stress_change(g);
      }
    return sigma;
  }

  template <int dim>
  FieldErrors
  ElasticFarField<dim>::compute_errors(
    const std::function<Tensor<1, dim>(const Point<dim> &)>          &u_exact,
    const std::function<SymmetricTensor<2, dim>(const Point<dim> &)> &s_exact,
    const std::function<bool(const Point<dim> &)>                    &inside) const
  {
    const QGauss<dim>                quad(prm_.degree + 2);
    FEValues<dim>                    fev(mapping_,
                      fe_,
                      quad,
                      update_values | update_gradients | update_quadrature_points |
                        update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    std::vector<Tensor<1, dim>>      uq(quad.size());
    std::vector<Tensor<2, dim>>      gq(quad.size());
    std::vector<double>              s(4, 0.);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fev.reinit(cell);
          fev[u].get_function_values(solution_, uq);
          fev[u].get_function_gradients(solution_, gq);
          for (unsigned int q = 0; q < quad.size(); ++q)
            {
              const Point<dim> &p = fev.quadrature_point(q);
              if (!inside(p))
                continue;
              const double                  w  = fev.JxW(q);
              const Tensor<1, dim>          ue = u_exact(p);
              const SymmetricTensor<2, dim> se = s_exact(p);
              const SymmetricTensor<2, dim> sh = sigma0_ + stress_change(gq[q]);
              s[0] += w * (uq[q] - ue).norm_square();
              s[1] += w * ue.norm_square();
              s[2] += w * (sh - se).norm() * (sh - se).norm();
              s[3] += w * (se - sigma0_).norm() * (se - sigma0_).norm();
            }
        }
    Utilities::MPI::sum(s, comm_, s);
    return {std::sqrt(s[0]), std::sqrt(s[1]), std::sqrt(s[2]), std::sqrt(s[3])};
  }

  namespace
  {
    /// Stress components and principal stresses (compression positive) from
    /// the displacement gradient, for DataOut.
    template <int dim>
    class StressPostprocessor : public DataPostprocessor<dim>
    {
    public:
      StressPostprocessor(const SymmetricTensor<2, dim> &sigma0,
                          const double                   lambda,
                          const double                   mu)
        : sigma0_(sigma0)
        , lambda_(lambda)
        , mu_(mu)
      {}

      void
      evaluate_vector_field(const DataPostprocessorInputs::Vector<dim> &in,
                            std::vector<Vector<double>>                &out) const override
      {
        for (unsigned int q = 0; q < in.solution_gradients.size(); ++q)
          {
            Tensor<2, dim> g;
            for (unsigned int i = 0; i < dim; ++i)
              g[i] = in.solution_gradients[q][i];
            const SymmetricTensor<2, dim> eps = symmetrize(g);
            // Compression positive for output, as at the user interface.
            const SymmetricTensor<2, dim> s =
              -(sigma0_ + lambda_ * trace(eps) * unit_symmetric_tensor<dim>() + 2. * mu_ * eps);
            const auto ev = eigenvectors(s);
            out[q](0)     = s[0][0];
            out[q](1)     = s[1][1];
            out[q](2)     = s[0][1];
            out[q](3)     = ev[0].first;       // sigma_1 (largest)
            out[q](4)     = ev[dim - 1].first; // sigma_3
            for (unsigned int d = 0; d < dim; ++d)
              out[q](5 + d) = ev[0].second[d]; // direction of sigma_1
          }
      }

      std::vector<std::string>
      get_names() const override
      {
        std::vector<std::string> n = {"stress_xx", "stress_yy", "stress_xy", "sigma_1", "sigma_3"};
        for (unsigned int d = 0; d < dim; ++d)
          n.emplace_back("sigma_1_direction");
        return n;
      }

      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        std::vector<DataComponentInterpretation::DataComponentInterpretation> v(
          5, DataComponentInterpretation::component_is_scalar);
        for (unsigned int d = 0; d < dim; ++d)
          v.push_back(DataComponentInterpretation::component_is_part_of_vector);
        return v;
      }

      UpdateFlags
      get_needed_update_flags() const override
      {
        return update_gradients;
      }

    private:
      SymmetricTensor<2, dim> sigma0_;
      double                  lambda_, mu_;
    };
  } // namespace

  template <int dim>
  void
  ElasticFarField<dim>::output_results(const std::string &dir,
                                       const unsigned int stage,
                                       const double       relaxation)
  {
    TimerOutput::Scope       t(timer_, "output");
    StressPostprocessor<dim> stress(sigma0_, lame_lambda_, mu_);
    DataOut<dim>             data_out;
    data_out.attach_dof_handler(dof_handler_);
    const std::vector<std::string> names(dim, "displacement");
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
      dim, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(solution_, names, DataOut<dim>::type_dof_data, interp);
    data_out.add_data_vector(solution_, stress);
    Vector<float> subdomain(triangulation_.n_active_cells());
    subdomain = static_cast<float>(triangulation_.locally_owned_subdomain());
    data_out.add_data_vector(subdomain, "subdomain");
    Vector<float> relax(triangulation_.n_active_cells());
    relax = static_cast<float>(relaxation);
    data_out.add_data_vector(relax, "relaxation");
    DataOutBase::VtkFlags flags;
    flags.write_higher_order_cells = prm_.degree > 1;
    data_out.set_flags(flags);
    data_out.build_patches(mapping_, prm_.degree, DataOut<dim>::curved_inner_cells);
    const std::string pvtu =
      data_out.write_vtu_with_pvtu_record(dir + "/", "far_field", stage, comm_, 3);
    pvd_records_.emplace_back(relaxation, pvtu);
    if (Utilities::MPI::this_mpi_process(comm_) == 0)
      {
        std::ofstream pvd(dir + "/far_field.pvd");
        DataOutBase::write_pvd_record(pvd, pvd_records_);
      }
  }

  template <int dim>
  void
  ElasticFarField<dim>::write_hole_csv(const std::string &file) const
  {
    // Values at the support points of the hole faces, from the owning cell.
    const std::vector<Point<dim - 1>> &unit = fe_.base_element(0).get_unit_face_support_points();
    const Quadrature<dim - 1>          q(unit);
    FEFaceValues<dim>                  fefv(mapping_,
                           fe_,
                           q,
                           update_values | update_gradients | update_quadrature_points);
    const FEValuesExtractors::Vector   u(0);
    std::vector<Tensor<1, dim>>        uq(q.size());
    std::vector<Tensor<2, dim>>        gq(q.size());
    std::vector<double>                rows; // 7 values per point
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == 0)
            {
              fefv.reinit(cell, face);
              fefv[u].get_function_values(solution_, uq);
              fefv[u].get_function_gradients(solution_, gq);
              for (unsigned int i = 0; i < q.size(); ++i)
                {
                  const Point<dim>     &x  = fefv.quadrature_point(i);
                  const double          th = std::atan2(x[1], x[0]);
                  SymmetricTensor<2, 2> sig;
                  if constexpr (dim == 2)
                    sig = -(sigma0_ + stress_change(gq[i]));
                  const auto   p = to_polar(sig, th);
                  const double c = std::cos(th), s = std::sin(th);
                  rows.insert(rows.end(),
                              {th * 180. / pi,
                               x.norm(),
                               p.sigma_r,
                               p.sigma_theta,
                               p.tau_rtheta,
                               uq[i][0] * c + uq[i][1] * s,
                               -uq[i][0] * s + uq[i][1] * c});
                }
            }
    const auto all = Utilities::MPI::gather(comm_, rows, 0);
    if (Utilities::MPI::this_mpi_process(comm_) != 0)
      return;
    std::vector<std::array<double, 7>> merged;
    for (const auto &r : all)
      for (std::size_t i = 0; i + 7 <= r.size(); i += 7)
        merged.push_back({{r[i], r[i + 1], r[i + 2], r[i + 3], r[i + 4], r[i + 5], r[i + 6]}});
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(),
                             merged.end(),
                             [](const auto &x, const auto &y) {
                               return std::abs(x[0] - y[0]) < 1e-9;
                             }),
                 merged.end());
    std::ofstream out(file);
    out << "# stresses compression positive [Pa], displacement of the "
           "excavation [m]\n"
        << "theta_deg,r_m,sigma_r_Pa,sigma_theta_Pa,tau_rtheta_Pa,u_r_m,"
           "u_theta_m\n";
    out << std::setprecision(10);
    for (const auto &r : merged)
      {
        for (unsigned int i = 0; i < 7; ++i)
          out << r[i] << (i < 6 ? "," : "\n");
      }
  }

  template <int dim>
  types::global_dof_index
  ElasticFarField<dim>::n_dofs() const
  {
    return dof_handler_.n_dofs();
  }

  template <int dim>
  unsigned int
  ElasticFarField<dim>::n_active_cells() const
  {
    return triangulation_.n_global_active_cells();
  }

  template class ElasticFarField<2>;
} // namespace cairn::fem
