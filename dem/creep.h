#pragma once

/**
 * @file
 * @brief Creep time stepping: physical time from seconds to years by creep steps Delta t, each
 * followed by mechanical equilibrium at the explicit step (docs/creep.md).
 *
 * The scheme (one creep step):
 *  1. Creep at constant force. Every viscoelastic chain (normal and shear, ball-ball and
 *     ball-wall, Kelvin and Burgers) advances its internal units exactly over Delta t under
 *     the force f it carries now (ViscoelasticUnit::advance_force with f1 = f):
 *       u_k += (f/K_k - u_k)(1 - exp(-K_k Delta t/C_k)),   u_c += f Delta t/C_m (Burgers),
 *     a creep displacement du_c = Delta u_k + Delta u_c of the chain under its current force.
 *  2. At fixed geometry the series spring takes up that creep: f -= K_m du_c (the normal force
 *     clamped at 0: no tension). Physical time += Delta t.
 *  3. Equilibrium: explicit steps (the engine's step, the laws' exact updates) until the
 *     unbalanced-force ratio is below a tolerance; the balls move and every contact takes
 *     its force back through K_m. Physical time = sum of the creep steps + the explicit steps.
 *
 * Error. The scheme is a splitting of creep (at frozen forces) and equilibrium (at frozen
 * creep): its error is that of holding each contact's force constant over Delta t while the
 * forces redistribute. When all chains of the assembly have the same shape (the same K_k/K_m,
 * the same retardation time C_k/K_k and, for Burgers, the same Maxwell time C_m/K_m) under
 * constant loads, every chain's creep displacement in a step is the same multiple of its
 * elastic deformation f/K_m, so the displacement field that equilibrium needs is the elastic
 * one scaled and the forces come back exactly: no redistribution, the scheme is exact for any
 * Delta t (up to the equilibrium tolerance, geometric nonlinearity and the creep during the
 * explicit steps' own short time). In general the error per unit time is first order in the
 * force redistribution per step; the stepper bounds it by the largest change of a contact or
 * bond force between the start and the end of a creep step, relative to the mean force
 * (CreepParameters::force_change_tolerance), and by a crack budget per step.
 *
 * Stress corrosion. Bonds that corrode (dem/bond/parallel_bond.h; a flat joint's elements,
 * dem/bond/flat_joint.h, whose bonded parts recede) shrink in step 1 as well, at
 * the stress they carry at the start of the step (the quasi-static assumption: the bond
 * stresses are held from the last equilibrium over Delta t; one explicit Euler step of each
 * bond's radius). Delta t is then also bounded so that no bond loses more than
 * CreepParameters::maximum_radius_loss of its radius: the error of a bond's time to failure is
 * first order in that fraction (its stress rises as its radius falls, by about the fraction
 * per step, and the last step overshoots the failure by at most one step). A bond whose
 * stress then exceeds its strength breaks in the first explicit step of the equilibrium (a
 * crack like any other), and the load it carried redistributes there.
 */

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "contact/linear.h"
#include "contact/viscoelastic.h"
#include "neighbor_search.h"

namespace cairn::dem
{
  class Simulation;

  /// Constants of a creep step Delta t for one chain (one exp per law and step, not per contact).
  struct ChainCreepStep
  {
    double km         = 0.0; ///< K_m (N/m)
    double inv_kk     = 0.0; ///< 1/K_k (m/N)
    double relax      = 0.0; ///< 1 - exp(-K_k Delta t/C_k)
    double dt_over_cm = 0.0; ///< Delta t/C_m (m/N); 0 for generalized Kelvin

    static ChainCreepStep
    of(const ViscoelasticUnit &u, double dt)
    {
      return {u.km, 1.0 / u.kk, -std::expm1(-u.kk / u.ck * dt), dt * u.inv_cm};
    }

    /// Creep of the Kelvin unit at constant force f over the step (exact): Delta u_k.
    double
    kelvin(double f, double uk) const
    {
      return (f * inv_kk - uk) * relax;
    }
    /// Creep of the Burgers dashpot at constant force f (exact): Delta u_c.
    double
    dashpot(double f) const
    {
      return f * dt_over_cm;
    }
  };

  /// Constants of a creep step for a contact law (normal and shear chains).
  struct ContactCreepStep
  {
    ChainCreepStep normal, shear;
  };

  /**
   * @brief Creep step of one chain at fixed geometry (steps 1 and 2 of the scheme): the units
   * advance at constant force f, the series spring loses K_m du_c. `no_tension` clamps the
   * force at 0 (the normal chain). Returns du_c. Works on ViscoelasticUnit::State (f, uk, uc)
   * and KelvinContactState::Chain (f, uk).
   */
  template <typename Chain>
  double
  creep_chain(const ChainCreepStep &c, bool no_tension, Chain &s)
  {
    const double duk = c.kelvin(s.f, s.uk);
    double       du  = duk;
    s.uk += duk;
    if constexpr (std::is_same_v<Chain, ViscoelasticUnit::State>)
      {
        const double duc = c.dashpot(s.f);
        s.uc += duc;
        du += duc;
      }
    s.f -= c.km * du;
    if (no_tension && s.f < 0.0)
      s.f = 0.0;
    return du;
  }

  /// The force a chain loses in the creep step, K_m du_c (without the clamp).
  template <typename Chain>
  double
  creep_force_loss(const ChainCreepStep &c, const Chain &s)
  {
    double du = c.kelvin(s.f, s.uk);
    if constexpr (std::is_same_v<Chain, ViscoelasticUnit::State>)
      du += c.dashpot(s.f);
    return c.km * du;
  }

  /// A force (f_n, f_s) and what the creep step takes from it, K_m du_c of its normal and its
  /// shear chain; `clamped`: f_n cannot go below 0 (a contact, an unbonded flat-joint element).
  struct ForceLoss
  {
    double fn, fs, loss_n, loss_s;
    bool   clamped;
  };

  /// The drop of Creep/drop measure, relative to `scale` (> 0), for contacts and viscous
  /// flat-joint elements alike: |(loss_n, loss_s)|, or with `losses_only` the decrease of
  /// |(f_n, f_s)| (f_n clamped at 0 when `clamped`), 0 when it grows.
  inline double
  force_drop(const ForceLoss &l, double scale, bool losses_only)
  {
    if (!losses_only)
      return std::hypot(l.loss_n, l.loss_s) / scale;
    const double n1 = l.clamped ? std::max(0.0, l.fn - l.loss_n) : l.fn - l.loss_n;
    return std::max(0.0, std::hypot(l.fn, l.fs) - std::hypot(n1, l.fs - l.loss_s)) / scale;
  }

  /// The relative drop of a contact's force in the creep step: |(K_m du_c) of the normal and
  /// the shear chain| over |(f_n, f_s)| (a chain's own force can be near 0, the shear chain of a
  /// contact along a principal direction: its own ratio would say nothing about the contact).
  ///
  /// `losses_only`: the relative decrease of |(f_n, f_s)| instead, with f_n clamped at 0
  /// (the same number when both chains lose in proportion; 0 for a contact whose force grows,
  /// e.g. an unloaded contact whose Kelvin units recover: its gain relative to its own small
  /// force says nothing about the clamp).
  template <typename Chain>
  double
  contact_drop(const ContactCreepStep &c, const Chain &n, const Chain &t, bool losses_only = false)
  {
    const double f = std::hypot(n.f, t.f);
    if (!(f > 0))
      return 0.0;
    const double ln = creep_force_loss(c.normal, n), ls = creep_force_loss(c.shear, t);
    return force_drop({n.f, t.f, ln, ls, true}, f, losses_only);
  }

  /// Creep steps of the laws: the linear law does not creep.
  inline bool
  creeps(const LinearLaw &)
  {
    return false;
  }
  inline bool
  creeps(const viscoelastic_detail::ViscoelasticLawBase &)
  {
    return true;
  }

  inline ContactCreepStep
  creep_step_of(const LinearLaw &, double)
  {
    return {};
  }
  inline ContactCreepStep
  creep_step_of(const viscoelastic_detail::ViscoelasticLawBase &law, double dt)
  {
    return {ChainCreepStep::of(law.normal, dt), ChainCreepStep::of(law.shear, dt)};
  }

  /// Creep step of one contact (both chains); a fresh contact has nothing to creep.
  inline void
  creep_contact(const ContactCreepStep &, LinearLaw::State &)
  {}
  inline void
  creep_contact(const ContactCreepStep &c, KelvinContactState &s)
  {
    if (!s.loaded())
      return;
    creep_chain(c.normal, true, s.normal);
    creep_chain(c.shear, false, s.shear);
  }
  inline void
  creep_contact(const ContactCreepStep &c, ViscoelasticContactState &s)
  {
    if (!s.loaded)
      return;
    creep_chain(c.normal, true, s.normal);
    creep_chain(c.shear, false, s.shear);
  }

  /// A contact at rest at the force it carries: each chain's Kelvin unit at f/K_k, the
  /// force unchanged (`c` of any step: only 1/K_k is used). The state of a contact that has
  /// carried its force for ever: its Kelvin units no longer move; a Burgers dashpot keeps
  /// flowing at f/C_m. The normal chain's length is tied to the overlap, so the shift of its
  /// Kelvin unit, f/K_k - u_k, goes into a length that no spring sees: a generalized Kelvin
  /// contact's offset (KelvinContactState::offset, the chain's length = overlap + offset),
  /// taken off a Burgers contact's dashpot displacement u_c (only u_k + u_c enters). The next
  /// explicit step at the same geometry then keeps the force. The shear chain works on
  /// increments and needs neither.
  inline void
  settle_contact(const ContactCreepStep &, LinearLaw::State &)
  {}
  template <typename State>
  void
  settle_contact(const ContactCreepStep &c, State &s)
  {
    bool loaded;
    if constexpr (std::is_same_v<State, KelvinContactState>)
      loaded = s.loaded();
    else
      loaded = s.loaded;
    if (!loaded)
      return;
    const double uk = s.normal.f * c.normal.inv_kk;
    if constexpr (std::is_same_v<State, KelvinContactState>)
      s.offset += uk - s.normal.uk;
    else
      s.normal.uc -= uk - s.normal.uk;
    s.normal.uk = uk;
    s.shear.uk  = s.shear.f * c.shear.inv_kk;
  }

  /// The relative drop of the contact's force in the creep step (contact_drop).
  inline double
  contact_creep_drop(const ContactCreepStep &, const LinearLaw::State &, bool)
  {
    return 0.0;
  }
  inline double
  contact_creep_drop(const ContactCreepStep &c, const KelvinContactState &s, bool losses_only)
  {
    return s.loaded() ? contact_drop(c, s.normal, s.shear, losses_only) : 0.0;
  }
  inline double
  contact_creep_drop(const ContactCreepStep &c, const ViscoelasticContactState &s, bool losses_only)
  {
    return s.loaded ? contact_drop(c, s.normal, s.shear, losses_only) : 0.0;
  }

  /// The force of one touching contact or intact bond, named by its pair (for a wall contact
  /// {-1 - wall, ball id}; a bond {a, b} with `bond` set).
  struct KeyedForce
  {
    PairKey      key;
    double       fn   = 0.0; ///< normal force (N), compression positive
    double       fs   = 0.0; ///< shear force (N)
    std::int64_t bond = 0;   ///< 1 for a bond, 0 for a contact
  };
  static_assert(std::is_trivially_copyable_v<KeyedForce>, "gathered as bytes");

  /// Settings of the creep stepper (a scene reads them from its `Creep` subsection).
  struct CreepParameters
  {
    double initial_step = 1.0;      ///< first Delta t (s)
    double minimum_step = 0.0;      ///< s; the step does not shrink below it
    double maximum_step = HUGE_VAL; ///< s
    double growth       = 2.0;      ///< largest factor of growth from one step to the next
    /// Largest change of a contact or bond force over a creep step (start to end of the
    /// re-equilibration), relative to the mean force at its start: above it the next step is
    /// halved; below it the next step grows by min(growth, 0.9 tolerance/change).
    double force_change_tolerance = 1e-2;
    /// Largest relative drop of a contact's force in the creep step (step 2; contact_drop):
    /// the step is halved before it is taken until it is below this (keeps the forces
    /// positive, the Coulomb cap mu f_n away from f_s and the equilibrium short).
    double maximum_drop = 0.5;
    /// The drop counts only decreases of a contact's force (contact_drop's losses_only): an
    /// assembly partly unloaded (an excavation) has contacts whose force grows back as their
    /// Kelvin units recover.
    bool drop_losses_only = false;
    long crack_budget     = 10; ///< bonds broken per creep step; above it the next step is halved
    /// Bonds that corrode (stress corrosion, dem/bond/parallel_bond.h): the largest fraction
    /// alpha of its radius a bond may lose in one creep step (a flat-joint element: the
    /// fraction of its length its bonded part may lose). The corrosion of a step is one
    /// explicit Euler step of the radius at the stress of the equilibrium before it, so a
    /// bond's time to failure is overestimated by about (alpha/2) beta_2 sigma/sigma_c
    /// relative (first order; tests/unit/test_stress_corrosion.cc measures 8.5 alpha at
    /// beta_2 = 20, sigma from 0.8 to 1 sigma_c). The default 0.01: 5-20 % for beta_2 = 10-40,
    /// below 0.1 decade on the log-time axis of a static-fatigue curve, where the lives of
    /// specimens at one stress scatter by about a decade; about 20 creep steps for a bond
    /// that fails after losing 20 % of its radius.
    double        maximum_radius_loss       = 0.01;
    double        equilibrium_ratio         = 1e-6; ///< unbalanced-force ratio of an equilibrium
    std::uint64_t check_interval            = 100;  ///< explicit steps between checks of the ratio
    std::uint64_t maximum_equilibrium_steps = 1000000; ///< per creep step
  };

  /// The stepper's state, a plain value a scene can write into its checkpoint.
  struct CreepState
  {
    double        step           = 0.0; ///< the next Delta t (s)
    double        creep_time     = 0.0; ///< sum of the creep steps taken (s)
    std::uint64_t creep_steps    = 0;   ///< creep steps taken
    std::uint64_t shrunk         = 0;   ///< steps after which the next one was halved
    std::uint64_t explicit_steps = 0;   ///< explicit steps of the equilibria
  };
  static_assert(std::is_trivially_copyable_v<CreepState>, "written as bytes into checkpoints");

  /// What one creep step did.
  struct CreepStepReport
  {
    double        time           = 0.0;  ///< physical time at its end (s)
    double        step           = 0.0;  ///< Delta t taken (s)
    double        next_step      = 0.0;  ///< Delta t of the next step (s)
    double        drop           = 0.0;  ///< largest relative drop of a contact's force in step 2
    double        force_change   = 0.0;  ///< largest force change over the step / mean force
    double        ratio          = 0.0;  ///< unbalanced-force ratio at the end of the equilibrium
    long          cracks         = 0;    ///< bonds broken in this step
    long          cracks_total   = 0;    ///< bonds broken so far
    std::uint64_t explicit_steps = 0;    ///< explicit steps of its equilibrium
    bool          converged      = true; ///< the equilibrium reached equilibrium_ratio
  };

  /// One progress line: "creep: t = ... s, dt = ... s, ratio ..., cracks ...".
  std::string
  progress_line(const CreepStepReport &r);

  /**
   * @brief Advances a Simulation by creep steps (the scheme at the top of this file) with an
   * adaptive Delta t. Collective: every rank calls step() with the same arguments.
   */
  class CreepStepper
  {
  public:
    explicit CreepStepper(const CreepParameters &prm);
    /// Continues from a saved state (a resumed run).
    CreepStepper(const CreepParameters &prm, const CreepState &state);

    /// One creep step of at most `limit` (s; e.g. the time left to the next output time),
    /// followed by its equilibrium. The simulation must be in equilibrium when it is called.
    CreepStepReport
    step(Simulation &sim, double limit = HUGE_VAL);

    /// The mechanical equilibrium after a creep step: explicit steps until balance (and
    /// whatever else the scene keeps in balance with the particles, e.g. a far field tied to
    /// them); returns the explicit steps taken and sets `converged`. Collective.
    using Equilibrium = std::function<std::uint64_t(Simulation &sim, bool &converged)>;
    /// step() with the scene's own equilibrium instead of equilibrate().
    CreepStepReport
    step(Simulation &sim, double limit, const Equilibrium &equilibrium);

    /// Explicit steps until the unbalanced-force ratio is below the tolerance (at least one
    /// check interval); returns the steps taken. Sets `converged`.
    std::uint64_t
    equilibrate(Simulation &sim, bool &converged) const;

    const CreepState &
    state() const
    {
      return state_;
    }
    const CreepParameters &
    parameters() const
    {
      return prm_;
    }

  private:
    CreepParameters prm_;
    CreepState      state_;
  };

  /// The largest |F_after - F_before| over the pairs of two sorted gathers (a pair in one only
  /// counts with 0 in the other), over the mean |F| of `before`.
  double
  relative_force_change(const std::vector<KeyedForce> &before,
                        const std::vector<KeyedForce> &after);
} // namespace cairn::dem
