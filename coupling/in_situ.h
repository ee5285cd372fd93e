#pragma once

#include <cstdint>
#include <functional>

#include "coupling/elasticity.h"
#include "coupling/overlap_coupling.h"
#include "dem/simulation.h"

namespace cairn::coupling
{
  /// @brief A particle zone, its overlap coupling and how it is relaxed: what every phase of a
  /// coupled procedure moves.
  struct CoupledZone
  {
    dem::Simulation                         &sim;
    OverlapCoupling                         &cpl;
    RelaxControl                             control;
    std::function<void(const RelaxResult &)> progress; ///< after each relaxation's exchanges
  };

  /// Love-Weber mean stress of the zone over the ring r_lo <= r < r_hi about the origin.
  Mat2
  ring_stress(const dem::Simulation &sim, double r_hi, double r_lo = 0);

  /// The largest relative error against sigma0 of the zone's mean stress over `rings` rings
  /// of equal area within r < r_hi: a band of spurious force would show as a ring off the
  /// applied stress (the patch test). Collective.
  double
  worst_ring_error(const dem::Simulation &sim, const Mat2 &sigma0, double r_hi, int rings);

  /// An affine strain increment d of the zone (balls and tie references: eps += d), one
  /// exchange, relaxed (zone.control, with `at_exchange` after each exchange if given);
  /// returns the relaxation's steps. Collective.
  std::uint64_t
  strain_increment(CoupledZone                                   &zone,
                   Mat2                                          &eps,
                   const Mat2                                    &d,
                   const std::function<void(const RelaxState &)> &at_exchange = {});

  /// The zone's installed state: its strain, measured stress and secant constants.
  struct InSituState
  {
    Mat2          eps   = Mat2::Zero(); ///< affine strain of the zone and the ties' reference
    Mat2          sigma = Mat2::Zero(); ///< mean stress over r < measure_radius
    Lame          lame;                 ///< secant constants (the first guess on entry)
    std::uint64_t steps = 0;            ///< relaxation steps spent
  };

  /// Target and control of the installation.
  struct InSituTarget
  {
    Mat2   sigma0;              ///< the in-situ stress (tension positive)
    double measure_radius = 0;  ///< the zone's mean stress over r < this (m)
    double tolerance      = 0;  ///< relative error of that stress to stop at
    int    iterations     = 6;  ///< at most
    int    first_parts    = 10; ///< sub-steps of the first increment
  };

  /// One iteration of the installation, for the caller's record (installation.csv).
  struct InSituIteration
  {
    int           iteration = 0;
    std::uint64_t steps     = 0;
    Mat2          eps, sigma;
    double        error = 0;
    Lame          lame;
  };

  /// Where install_in_situ is at an exchange of one of its relaxations: enough, with the
  /// InSituState and the zone's balls, to continue it from a checkpoint.
  struct InSituPoint
  {
    int           iteration = 0, part = 0;
    std::uint64_t steps = 0; ///< the iteration's steps before this part's relaxation
    RelaxState    relax;     ///< the relaxation of this part
  };

  /// The checkpoints of an installation: `at_exchange` after every exchange of its
  /// relaxations (it may throw to stop the run); `start`: continue from that point (the zone
  /// and the InSituState restored as they were there), null: a fresh installation.
  struct InSituCheckpoints
  {
    std::function<void(const InSituPoint &)> at_exchange;
    const InSituPoint                       *start = nullptr;
  };

  /**
   * @brief Strains the zone to the target stress with its measured constants: eps is
   * corrected by C^-1 (sigma0 - sigma), C the secant constants fitted to the strain and the
   * stress change since `sigma_start` (Lame::fit), until the zone's mean stress is within
   * `tolerance` of sigma0 (coupling/README.md, "In-situ state"). The first increment goes in
   * `first_parts` relaxed sub-steps (a jump to the full in-situ strain would load bonds beyond
   * their equilibrium share before the packing's non-affine relaxation and break some).
   * `state` holds the first guess of the constants and the zone's stress on entry.
   * `checkpoints`: the safe points and the resumption (InSituCheckpoints). Collective.
   */
  void
  install_in_situ(CoupledZone                                        &zone,
                  const InSituTarget                                 &target,
                  const Mat2                                          sigma_start,
                  InSituState                                        &state,
                  const std::function<void(const InSituIteration &)> &record      = {},
                  const InSituCheckpoints                            &checkpoints = {});

  /// What a probe of the zone's constants measured.
  struct ProbeResult
  {
    Lame          lame;      ///< secant constants of the probe's stress change
    std::uint64_t steps = 0; ///< relaxation steps of the probe (both ways)
  };

  /**
   * @brief The zone's constants from a probe: a strain increment of `fraction` x the installed
   * strain (the in-situ stress's shape: volumetric and deviatoric), relaxed, measured over
   * r < measure_radius, and taken back. Updates state.lame, state.sigma (the stress after the
   * probe is taken back) and state.steps. Collective.
   */
  ProbeResult
  probe_constants(CoupledZone &zone,
                  double       measure_radius,
                  InSituState &state,
                  double       fraction = 0.05);
} // namespace cairn::coupling
