#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "coupling/far_fields.h"
#include "coupling/in_situ.h"
#include "dem/simulation.h"
#include "fem/elastic_far_field.h"

namespace cairn::coupling
{
  /**
   * @brief The supports of an excavated opening: the forces the removed balls gave the balls
   * that remain (FLAC's relax: released in stages). Held on every rank for every support
   * ball, by id, so that a support ball that migrates to another rank is still released.
   */
  struct Supports
  {
    std::vector<dem::BallId> ids;
    std::vector<dem::Vec2>   force; ///< the removed balls' force on the ball (N)
    std::vector<dem::Vec2>   x;     ///< where the ball was at the excavation

    /// Applies factor x force to each support ball (set where it is owned).
    void
    apply(dem::Simulation &sim, double factor) const;
  };

  /// What the excavation removed and left behind.
  struct Opening
  {
    long     removed = 0; ///< balls removed (all ranks)
    Supports supports;
    /// The wall balls' positions at the excavation (rank 0), for the wall convergence.
    std::map<dem::BallId, dem::Vec2> wall;
  };

  /**
   * @brief Excavates the disc r < radius: records the wall balls (radius <= r < radius +
   * wall_width, on rank 0), removes the balls inside (contacts and bonds between the others
   * keep their history), takes the removed balls' forces on the balls with r < radius +
   * support_reach as supports (gathered on every rank) and applies them in full, so the zone
   * is still in equilibrium. Collective.
   */
  Opening
  excavate(dem::Simulation &sim, double radius, double wall_width, double support_reach);

  /// The release schedule: after stage k of n the supports carry 1 - k/n of their force.
  inline double
  relaxation(unsigned int k, unsigned int n)
  {
    return double(k) / n;
  }

  /**
   * @brief The elastic predictor of a stage: the supports set to `factor` and the unbalance
   * this leaves moved through the predictor (OverlapCoupling::coarse_correction: the elastic
   * response of the whole domain), then one exchange. Collective.
   */
  void
  predict(CoupledZone             &zone,
          const Supports          &supports,
          double                   factor,
          fem::ElasticFarField<2> &predictor);

  /// How the stages run.
  struct StageControl
  {
    unsigned int  stages      = 1;
    std::uint64_t min_steps   = 0;     ///< per stage (RelaxControl::min_steps)
    std::uint64_t quiet_steps = 0;     ///< per stage (RelaxControl::quiet_steps)
    bool          coarse      = false; ///< coarse corrections with the predictor in the relaxation
    /// The release all at once (one stage; `stages` must be 1): the supports dropped to zero
    /// with no elastic predictor, `dynamic_steps` explicit steps with the far-field exchanges
    /// and no coarse correction (the assembly's own dynamic response to the release), then the
    /// stage's relaxation with a coarse correction every `at_once_coarse_every` exchanges (0:
    /// none; the far field's quasi-static response, not physics of the release). Its minimum
    /// and maximum steps count from the end of the dynamic phase.
    bool          at_once              = false;
    std::uint64_t dynamic_steps        = 0;
    unsigned int  at_once_coarse_every = 0;
  };

  /// Where a run of the stages starts: after stage `done`, or inside stage `running` (> 0)
  /// at the relaxation state `relax` (a resumed checkpoint).
  struct StageStart
  {
    unsigned int done    = 0;
    unsigned int running = 0;
    RelaxState   relax;
  };

  /// The hooks of the stage loop.
  struct StageHooks
  {
    /// After every exchange of stage k's relaxation (a checkpoint where one is due; it may
    /// throw to stop the run). Empty: none.
    std::function<void(unsigned int k, const RelaxState &)> at_exchange;
    /// After stage k has run to equilibrium (or to its step limit), with its relaxation.
    std::function<void(unsigned int k, double relaxation, const RelaxResult &)> after_stage;
    /// The release all at once: after every exchange of its dynamic phase (the last one has
    /// steps >= StageControl::dynamic_steps). Empty: none.
    std::function<void(const RelaxState &)> in_dynamic_phase;
  };

  /**
   * @brief The excavation's stages start.done + 1 .. control.stages: each releases the
   * supports to 1 - relaxation(k), starts with the elastic predictor (skipped for a stage
   * continued from a checkpoint: its supports, ties and anchors are ball state) and relaxes
   * the coupled zone (zone.control with the stage's minimum and quiet steps). The release
   * all at once (control.at_once) instead drops the supports to zero and cycles the zone
   * dynamically before its relaxation (StageControl). Collective.
   */
  void
  run_stages(CoupledZone             &zone,
             const Supports          &supports,
             fem::ElasticFarField<2> &predictor,
             const StageControl      &control,
             const StageStart        &start,
             const StageHooks        &hooks);

  /// The wall balls' positions at the excavation and their displacements (rank 0).
  struct WallDisplacement
  {
    std::vector<dem::Vec2> X, u;
  };

  /**
   * @brief The elastic reference of the wall's convergence in the same box and boundary (a
   * finite box is not Kirsch's infinite plate, REFERENCE.md 4.3): the released supports, the
   * point forces -force at the support balls, on the predictor alone; its displacement at the
   * wall balls. Collective.
   */
  WallDisplacement
  elastic_wall_displacement(FarFields &far, const Opening &opening);
} // namespace cairn::coupling
