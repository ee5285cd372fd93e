#pragma once

#include <deal.II/base/parameter_handler.h>

#include <mpi.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "coupling/elasticity.h"
#include "coupling/overlap_coupling.h"
#include "dem/simulation.h"
#include "fem/elastic_far_field.h"

namespace cairn::coupling
{
  /**
   * @brief The far-field options of a coupled opening, declared and read in one place (in the
   * scene's subsection, `section`): the box, the mesh and solver of the tied far field, the
   * tie stiffness and the far field's constants. The three far fields of the procedure (tied,
   * coarse, predictor: FarFields) are built from them.
   */
  struct FarFieldOptions
  {
    double       width          = 260;  ///< side of the far-field box (m)
    bool         coupled        = true; ///< false: a full particle model, no tied far field
    unsigned int cells_around   = 0;    ///< cells around the band's inner circle; 0: auto
    unsigned int degree         = 2;
    bool         cg_amg         = false; ///< false: MUMPS, factorized once
    unsigned int max_iterations = 5000;  ///< CG limit (cg amg)
    double       penalty_factor = 1;     ///< tie stiffness per ball / pair stiffness
    double       youngs_modulus = 0;     ///< Pa; 0: the zone's measured constants
    double       poisson_ratio  = 0;     ///< with a given Young's modulus only

    /// Declares the entries in the current subsection.
    static void
    declare(dealii::ParameterHandler &prm);
    /// Reads them from the current subsection (named `section` in error messages).
    void
    parse(const dealii::ParameterHandler &prm, const std::string &section);
    /// Throws InputError("<section>/<entry>: ...") on bad input.
    void
    check() const;

    std::string section = "Tunnel";
  };

  /// Where the far fields sit: the opening, the band, the in-situ stress.
  struct FarFieldSetting
  {
    double opening_radius = 0;       ///< a (m)
    double r_inner = 0, r_outer = 0; ///< the band (m)
    double band_width = 0;           ///< r_outer - r_inner as given (sizes the auto mesh)
    double sigma1 = 0, sigma3 = 0, sigma1_angle = 0; ///< compression positive (Pa, degrees)
  };

  /// The far field's mean-stress error over the band and its pointwise deviation.
  struct BandStress
  {
    double mean_error = 0; ///< |mean sigma_h - sigma0| / |sigma0|, area-weighted samples
    double scatter    = 0; ///< largest pointwise |sigma_h - sigma0| / |sigma0|
  };

  /**
   * @brief The three elastic models of a coupled excavation, built from one FarFieldOptions,
   * with the constants measured on the particle zone (unless the options give them):
   * - the tied far field (the box minus the disc r < r_inner, blended over the band, not
   *   pinned: the ties hold it), absent for a full particle model;
   * - the coarse model of the relaxation: the whole domain, a small hole at the centre
   *   (the particles fill it), no band;
   * - the predictor of each excavation stage: the whole box with the hole a (on rollers in a
   *   full particle model, whose boundary balls hold the box).
   * The one place where the particles' Eigen vectors and the far field's deal.II points meet
   * (besides OverlapCoupling).
   */
  class FarFields
  {
  public:
    FarFields(MPI_Comm               comm,
              const FarFieldOptions &options,
              const FarFieldSetting &setting,
              const Lame            &measured);

    MPI_Comm
    comm() const
    {
      return comm_;
    }
    /// The tied far field's parameters (the constants it got, the mesh, the solver).
    const fem::ElasticFarFieldParameters &
    parameters() const
    {
      return fp_;
    }
    fem::ElasticFarFieldParameters
    coarse_parameters() const;
    fem::ElasticFarFieldParameters
    predictor_parameters() const;

    /// Builds the tied far field, connects it to `cpl` and assembles it (nothing for a full
    /// particle model). Collective.
    void
    tie(OverlapCoupling &cpl);
    /// Builds and assembles the coarse model. Collective.
    void
    build_coarse();
    /// Builds and assembles the predictor. Collective.
    void
    build_predictor();

    fem::ElasticFarField<2> *
    tied()
    {
      return tied_.get();
    }
    const fem::ElasticFarField<2> *
    tied() const
    {
      return tied_.get();
    }
    fem::ElasticFarField<2> &
    coarse()
    {
      return *coarse_;
    }
    fem::ElasticFarField<2> &
    predictor()
    {
      return *predictor_;
    }
    const fem::ElasticFarField<2> &
    predictor() const
    {
      return *predictor_;
    }

    /// The tied far field's stress over the band (6 rings x 96 points, sampled on rank 0)
    /// against sigma0; zero without a tied far field. Result on every rank. Collective.
    BandStress
    band_stress(const Mat2 &sigma0) const;

    /// The predictor's displacement at `at` under point forces `forces` at `points` (each
    /// rank passes its own points; the result is for its own `at`). Collective.
    std::vector<dem::Vec2>
    predictor_response(const std::vector<dem::Vec2> &points,
                       const std::vector<dem::Vec2> &forces,
                       const std::vector<dem::Vec2> &at);

  private:
    MPI_Comm                                 comm_;
    FarFieldOptions                          options_;
    FarFieldSetting                          setting_;
    fem::ElasticFarFieldParameters           fp_;
    std::ostringstream                       tied_log_, coarse_log_, predictor_log_;
    std::unique_ptr<fem::ElasticFarField<2>> tied_, coarse_, predictor_;
  };
} // namespace cairn::coupling
