#pragma once

#include <Eigen/Dense>
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "dem/simulation.h"
#include "fem/elastic_far_field.h"

namespace cairn::coupling
{
  /// The overlap band and the tie between its balls and the far field (README.md here).
  struct OverlapParameters
  {
    dem::Vec2 centre  = dem::Vec2::Zero();
    double    r_inner = 0; ///< band inner radius: particles only inside (m)
    double    r_outer = 0; ///< band outer radius: continuum only outside (m)
    double    penalty = 0; ///< tie stiffness per ball k_p (N/m per m thickness)
    /// Boundary balls instead of a band (a full particle model, no far field): the balls for
    /// which this is true are tied at weight 1 to fixed anchors X + eps0 X (PFC's boundary
    /// balls at a prescribed displacement); no blend, connect() is not called. Empty: the band.
    std::function<bool(const dem::Vec2 &)> boundary;
    /// The far-field displacements handed to the particles (anchors, predictor moves) are
    /// rounded to this grid (m). The direct solve is the same on any rank count
    /// (fem/canonical_direct_solver.h), CG with BoomerAMG is not, and a bonded zone that
    /// cracks amplifies 1e-16 into a different crack pattern; rounded, the DEM sees the same
    /// numbers on any rank count with either solver (unless a value falls within round-off
    /// of a grid point, about 1e-8 per value). 1e-10 m: a tie force of k x 1e-10, 1e-6 of a
    /// contact force here. 0 = off.
    double quantum = 1e-10;
    /// The balls come from a checkpoint and carry their ties: keep them (tether fields).
    bool restored = false;
  };

  /// Outcome of a quasi-static relaxation of the coupled pair (OverlapCoupling::relax).
  struct RelaxResult
  {
    std::uint64_t steps = 0, exchanges = 0;
    double        ratio = 0, anchor_change = 0;
    bool          converged = false;
  };

  /// Where a relax() call is after an exchange: enough to continue it from a checkpoint.
  struct RelaxState
  {
    RelaxResult   result;
    std::uint64_t last_break  = 0;  ///< step (of the call) of the last change in the crack count
    long          last_cracks = -1; ///< crack count then; -1: a fresh call (the current count)
  };

  /// Control of the quasi-static relaxation of the coupled pair.
  struct RelaxControl
  {
    std::uint64_t interval         = 200;    ///< DEM steps between exchanges
    std::uint64_t max_steps        = 200000; ///< per call
    double        ratio_tolerance  = 1e-4;   ///< unbalanced-force ratio of the particles
    double        anchor_tolerance = 1e-6;   ///< max anchor change per exchange (m)
    unsigned int  coarse_every     = 5;      ///< exchanges between coarse corrections
    /// No coarse correction until the call has run more than this many steps (a dynamic
    /// phase first: the first comes after the first cycle that ends past it).
    std::uint64_t coarse_from = 0;
    std::uint64_t min_steps        = 0;      ///< per call, before convergence is accepted
    /// Converged also needs no bond broken in the last quiet_steps (a failing zone keeps
    /// breaking bonds after the unbalanced force has dropped: progressive failure).
    std::uint64_t quiet_steps = 0;
    /// Called after every exchange with the loop's state (collective): a mid-stage checkpoint
    /// (the tunnel's; after a signal it throws Interrupted from there).
    std::function<void(const RelaxState &)> at_exchange;
    /// Continue a call from this state (a resumed checkpoint); null: a fresh call.
    const RelaxState *start = nullptr;
  };

  /**
   * @brief Bridging-domain overlap coupling of a particle zone (dem::Simulation) and an
   * elastic continuum (fem::ElasticFarField with a band) over the annulus
   * r_inner <= r <= r_outer. Algorithm, weights, exchange and the stability argument:
   * coupling/README.md.
   *
   * The far field may be absent (connect() not called): the band is then driven by the
   * affine field eps0 X alone (used to install the in-situ state and to measure the
   * assembly's elastic constants before the continuum is built from them).
   */
  class OverlapCoupling
  {
  public:
    /// Tethers every owned ball whose current centre is in the band (r >= r_inner) to its
    /// present position (its reference X) and weights the particle forces. Collective.
    OverlapCoupling(dem::Simulation &sim, const OverlapParameters &prm);

    /// Ties the far field: its mesh must have the hole at r_inner and band_outer = r_outer.
    /// Registers the springs; call before far_field.assemble(). Collective.
    void
    connect(fem::ElasticFarField<2> &far_field);

    /// Affine pre-strain of the particles' reference (tension positive): anchors are
    /// X + eps0 X + u_h(X). Set before the in-situ state is installed.
    void
    set_reference_strain(const Eigen::Matrix2d &eps0);
    const Eigen::Matrix2d &
    reference_strain() const
    {
      return eps0_;
    }

    /// One exchange: far-field solve with the band balls' present positions, new anchors.
    /// Returns the largest anchor change (m, all ranks). Collective.
    double
    exchange();

    /**
     * @brief A coarse correction: the particles' unbalanced forces (contacts, bonds, ties,
     * supports) go through the shape functions of `coarse`, an elastic model of the whole
     * domain with the particles' constants (no band); its displacement moves every ball. The
     * slow modes of the exchange (the particle zone and the far field moving together against
     * their stiff ties, e.g. a common dilation) are removed in one step. Balls inside the
     * coarse model's hole use the displacement at the hole's edge and give no force.
     * Collective. Returns the largest displacement applied (m).
     */
    double
    coarse_correction(fem::ElasticFarField<2> &coarse);

    /// Runs the particles, exchanging every control.interval steps, until the unbalanced
    /// ratio and the anchor change are below their tolerances (or max_steps).
    RelaxResult
    relax(const RelaxControl                             &control,
          const std::function<void(const RelaxResult &)> &progress = {},
          fem::ElasticFarField<2>                        *coarse   = nullptr);

    /// Sum over the band balls of the tie forces and of their magnitudes (N); and the
    /// moment about the centre (N m). Summed in ball-id order: the same bits on any rank
    /// count. All ranks; collective.
    struct TieForces
    {
      dem::Vec2 sum    = dem::Vec2::Zero();
      double    moment = 0, magnitude = 0;
      long      balls = 0;
    };
    TieForces
    tie_forces() const;

    long
    band_balls() const
    {
      return band_balls_;
    }
    const OverlapParameters &
    parameters() const
    {
      return prm_;
    }
    /// The far-field displacement at the band balls' reference positions, last exchange.
    double
    max_far_field_displacement() const
    {
      return max_u_;
    }

  private:
    /// The owned band balls' slots, sorted by id (the order of the far-field points).
    std::vector<std::size_t>
    band_slots() const;
    dem::Vec2
    quantize(const dem::Vec2 &u) const;
    /// fe.solve(rhs, x); a failed solve becomes a dem::GuardError naming the step.
    void
    solve_at_step(fem::ElasticFarField<2>    &fe,
                  const fem::LA::MPI::Vector &rhs,
                  fem::LA::MPI::Vector       &x) const;

    dem::Simulation         &sim_;
    OverlapParameters        prm_;
    fem::ElasticFarField<2> *fe_         = nullptr;
    Eigen::Matrix2d          eps0_       = Eigen::Matrix2d::Zero();
    long                     band_balls_ = 0;
    double                   max_u_      = 0;
  };
} // namespace cairn::coupling
