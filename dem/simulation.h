#pragma once

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "balls.h"
#include "bond/models.h"
#include "contact/models.h"
#include "creep.h"
#include "decomposition.h"
#include "domain.h"
#include "forces.h"
#include "walls.h"

namespace cairn::dem
{
  /// Engine settings that do not depend on the scene's geometry.
  struct SimulationParameters
  {
    Vec2   gravity              = Vec2::Zero(); ///< m/s^2
    double local_damping        = 0.7;          ///< PFC local damping coefficient alpha
    double viscous_normal       = 0.0;          ///< critical damping ratio of the normal dashpots
    double viscous_shear        = 0.0;          ///< ... of the shear dashpots
    double time_step            = 0.0;          ///< s; 0 = automatic (safety x critical)
    double safety_factor        = 0.8;          ///< of the critical step, for the automatic step
    double skin                 = 0.0;          ///< m; 0 = 0.2 x the mean radius
    bool   track_energy         = false;        ///< accumulate kinetic, strain and damping energy
    double max_radius           = 0.0;   ///< m; 0 = from the balls. Larger if radii will grow
    double guard_fraction       = 0.5;   ///< stop if a ball moves more than this x R per step
    double overlap_guard        = 0.5;   ///< stop if a contact overlaps more than this x R_min
    bool   allow_above_critical = false; ///< accept a step above the estimate (studies only)
    /// Stop if a ball moves more than this x R in one step: a contact it meets would gain that
    /// much overlap in a single step (an impact too fast for the step). 0 = off.
    double impact_fraction = 0.1;
  };

  /**
   * One-line InputError for bond settings no installation can use (a modulus, stiffness ratio
   * or radius multiplier not positive; a negative strength mean or std; a negative gap),
   * naming the Bonds/ parameter. Simulation::install_bonds calls it; a scene calls it when it
   * reads its parameters, so that a bad value stops the run before a genesis of minutes.
   * `contact`: contact bonds, which have no modulus or stiffness ratio of their own.
   */
  void
  check_bond_settings(const ParallelBondLaw &law,
                      const BondStrengths   &strengths,
                      double                 gap,
                      bool                   contact = false);
  /// The same for flat joints (their own parameters included: elements, friction angle,
  /// residual friction, slit fraction).
  void
  check_bond_settings(const FlatJointLaw &law, const BondStrengths &strengths, double gap);

  /// An intact bond as output sees it: the ids of its balls (a < b) and its forces.
  struct BondRecord
  {
    std::int64_t a = 0, b = 0;
    double       fn = 0; ///< normal force (N), compression positive
    double       fs = 0; ///< shear force (N)
    double       m  = 0; ///< moment (N m)
    /// Half the width of its section (m): lambda min(R_a, R_b), a parallel bond's Rbar as
    /// stress corrosion leaves it, a flat joint's half length; 0 for a contact bond.
    double radius = 0;
  };

  /// The run went unstable (NaN force, a ball jumping more than a fraction of its radius, an
  /// overlap beyond a fraction of the smaller radius).
  class GuardError : public std::runtime_error
  {
  public:
    explicit GuardError(const std::string &what)
      : std::runtime_error(what)
    {}
  };

  /// Global measures of the state after a step (reduced over all ranks).
  struct Diagnostics
  {
    std::uint64_t step            = 0;
    double        time            = 0;
    long          balls           = 0;
    long          contacts        = 0; ///< touching ball-ball and ball-wall contacts
    double        mean_unbalanced = 0; ///< mean |F| over the free balls (N)
    double mean_contact_force     = 0; ///< mean |F| over touching or bonded pairs, a bond's force
                                       ///< added to its contact's (N)
    double unbalanced_ratio = 0;       ///< mean_unbalanced / mean_contact_force (PFC's ratio)
    double kinetic_energy   = 0;       ///< J, translational + rotational, at the step's mid-point
    double strain_energy    = 0;       ///< J, stored in the contacts
    double damping_work     = 0;       ///< J dissipated by local damping since the start
    double max_speed        = 0;       ///< m/s
    long   bonds            = 0;       ///< intact bonds
    long   cracks_tension   = 0;       ///< cracks in tension so far (a broken bond; a flat
                                       ///< joint's broken element)
    long cracks_shear = 0;             ///< cracks in shear so far
    // Energy accounting, only with SimulationParameters::track_energy (J since the start):
    double boundary_work = 0;     ///< work done by the walls on the balls, sum F . v_wall dt
    double slip_work     = 0;     ///< dissipated by Coulomb slip, plus the energy left in
                                  ///< a contact's springs when it opens (its state resets)
    double viscous_work      = 0; ///< dissipated by the viscous contact dashpots
    double bond_break_energy = 0; ///< strain energy of the bonds at the step they broke
  };

  /**
   * @brief The 2D DEM engine: balls, walls, one contact law, explicit central differences.
   *
   * Usage: add the same balls and walls on every rank, setup(), then cycle(n) as often as
   * needed. One step (cycle) = detect_contacts (Verlet list rebuilt when a ball has moved more
   * than half the skin since the last build: migration, ghosts, pair search), compute_forces
   * (pairs, walls, body forces), integrate (local damping, fixity, positions, walls),
   * then ghosts are refreshed.
   */
  class Simulation
  {
  public:
    Simulation(MPI_Comm                    comm,
               const Domain               &domain,
               const SimulationParameters &prm,
               const ContactModel         &ball_law,
               const ContactModel         &wall_law);

    /// Adds a ball (call with the same list on every rank before setup()).
    void
    add_ball(const Balls::Record &ball);
    /// A record for a disc of unit thickness: m = rho pi R^2, I = m R^2 / 2.
    static Balls::Record
    make_ball(BallId id, const Vec2 &x, double radius, double density);
    std::size_t
    add_wall(const Wall &wall);

    /// Distributes the balls, builds the contact lists, sets the step. Throws InputError for a
    /// scene that cannot run (no balls, ball outside a non-periodic domain, step too large).
    void
    setup();

    /// The next step rebuilds the contact lists and re-estimates the critical step (after a
    /// change of masses, stiffnesses or tethers).
    void
    request_rebuild()
    {
      need_rebuild_ = true;
    }

    /// Runs n steps; the last one computes the diagnostics.
    void
    cycle(std::uint64_t n);

    /// The phases of one step.
    /// Whether the next detect_contacts() rebuilds (requested, or a ball moved more than half
    /// the skin since the last build); collective.
    bool
    rebuild_due();
    void
    detect_contacts();
    void
    compute_forces(bool diagnose);
    void
    integrate(bool diagnose);

    const Diagnostics &
    diagnostics() const
    {
      return diag_;
    }
    double
    time() const
    {
      return time_;
    }
    std::uint64_t
    step() const
    {
      return step_;
    }
    double
    time_step() const
    {
      return dt_;
    }
    /// PFC estimate min sqrt(m/k), sqrt(I/k_rot) over the balls, without the safety factor.
    double
    critical_time_step() const
    {
      return dt_crit_;
    }
    std::uint64_t
    rebuilds() const
    {
      return rebuilds_;
    }
    double
    skin() const
    {
      return skin_;
    }

    Balls &
    balls()
    {
      return balls_;
    }
    const Balls &
    balls() const
    {
      return balls_;
    }
    std::vector<Wall> &
    walls()
    {
      return walls_;
    }
    const Decomposition &
    decomposition() const
    {
      return *decomp_;
    }
    const SimulationParameters &
    parameters() const
    {
      return prm_;
    }
    MPI_Comm
    comm() const
    {
      return comm_;
    }
    long
    total_balls() const;

    /// All owned balls of all ranks, sorted by id, on rank 0 (empty elsewhere).
    std::vector<Balls::Record>
    gather_balls() const;

    /**
     * Installs parallel bonds between all balls closer than R_a + R_b + gap (gap <= skin), at
     * zero force in the current geometry (call after setup(), e.g. once the specimen is at its
     * initial stress). Returns the number of bonds (all ranks).
     */
    long
    install_bonds(const ParallelBondLaw &law, const BondStrengths &strengths, double gap)
    {
      check_bond_settings(law, strengths, gap);
      return install_bonds(BondModel(law), strengths, gap);
    }
    /**
     * Installs bonds of any model (BondModel) between those pairs, with strengths drawn by
     * the model. A scene uses one bond model: installing another model's bonds while bonds
     * exist is an InputError.
     */
    long
    install_bonds(const BondModel &model, const BondStrengths &strengths, double gap);
    /**
     * Installs contact bonds (PFC's contact-bond model, ContactBondLaw) instead, between the
     * same pairs; needs the linear contact law, whose stiffnesses the bonds take. Strengths
     * are stresses over the section 2 lambda min(R) t (ContactBondLaw). A scene uses one bond
     * model.
     */
    long
    install_contact_bonds(double radius_multiplier, const BondStrengths &strengths, double gap);
    /// Installs flat joints (FlatJointLaw) between the same pairs: each pair's interface
    /// replaces its contact (its pair leaves the contact lists while the interface exists).
    /// Strengths: tensile mean/std = sigma_b, shear mean/std = the cohesion c_b, per element.
    long
    install_bonds(const FlatJointLaw &law, const BondStrengths &strengths, double gap)
    {
      check_bond_settings(law, strengths, gap);
      return install_bonds(flat_joint_model(law), strengths, gap);
    }
    /// One or the other: contact bonds take law.radius_multiplier only.
    long
    install_bonds(const ParallelBondLaw &law,
                  const BondStrengths   &strengths,
                  double                 gap,
                  bool                   contact)
    {
      return contact ? install_contact_bonds(law.radius_multiplier, strengths, gap) :
                       install_bonds(law, strengths, gap);
    }
    /// Of the bonds of the last installation, those inside one grain (BondStrengths::grains;
    /// all ranks).
    long
    bonds_inside_grains() const
    {
      return bonds_inside_grains_;
    }
    /// True once contact bonds (rather than parallel bonds) are installed.
    bool
    contact_bonds() const
    {
      return std::holds_alternative<BondStore<ContactBondLaw>>(bond_stores_);
    }
    /// The model of the installed bonds (ParallelBondLaw's name before any installation).
    std::string
    bond_model_name() const
    {
      return std::visit([](const auto &store) { return std::string(store.law.name); },
                        bond_stores_);
    }
    /// All cracks so far, on rank 0 (sorted by step, then ball ids); empty elsewhere.
    std::vector<Crack>
    gather_cracks() const;
    /// All intact bonds, on rank 0 (sorted by ball ids); empty elsewhere.
    std::vector<BondRecord>
    gather_bonds() const;

    /// Sets the friction coefficient of the ball and wall contact laws (e.g. after genesis).
    void
    set_friction(double ball_mu, double wall_mu)
    {
      std::visit(
        [&](auto &store) {
          store.ball_law.mu = ball_mu;
          store.wall_law.mu = wall_mu;
        },
        stores_);
    }

    /// Multiplies every radius by `factor` (masses follow, density kept): radius expansion.
    void
    scale_radii(double factor);
    /// Multiplies each owned ball's radius by factor(record, touching contacts) (floater
    /// growth); the radii must stay within SimulationParameters::max_radius.
    void
    scale_radii(const std::function<double(const Balls::Record &, int)> &factor);
    /// Removes the owned balls for which `remove(record, touching contacts)` is true (floaters,
    /// excavation); returns how many were removed on all ranks. keep_history = false drops
    /// every contact history and bond (genesis, before bonds exist); true keeps those between
    /// the remaining balls (excavation).
    template <typename Predicate>
    long
    remove_balls(Predicate remove, bool keep_history = false);
    /// Number of touching contacts (balls and walls) of each owned ball, in the last step.
    std::vector<int>
    contact_counts() const;
    /// Stress in the balls, Love-Weber average sigma = (1/A) sum_c x_c (x) f_c over the
    /// ball-ball contacts whose contact point lies in the box [lo, hi] (A = its area);
    /// tension positive, Pa (unit thickness). Sums over all ranks.
    Eigen::Matrix2d
    average_stress(const Vec2 &lo, const Vec2 &hi) const;
    /// The same over the contacts whose contact point satisfies `inside`, divided by `area`.
    Eigen::Matrix2d
    average_stress(const std::function<bool(const Vec2 &)> &inside, double area) const;
    /// Stress carried by the balls whose centres satisfy `inside`, PFC's measurement-region
    /// form: sum over those balls of sum_c (x_c - x_p) (x) f_c (ball-ball contacts and bonds),
    /// and their volume sum_p pi R_p^2 (unit thickness); `moment / volume` is the balls' mean
    /// stress, times the packing's solid fraction (1 - n) the stress of the material. Whole
    /// balls in numerator and denominator: a region boundary that cuts a layered packing
    /// between rows does not alias (the contact-point average above counts a row of contact
    /// points wholly in or out against a fixed area). Sums over all ranks in fixed point.
    struct BallStress
    {
      Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
      double          volume = 0;
    };
    BallStress
    ball_stress(const std::function<bool(const Vec2 &)> &inside) const;

    /// Weights contact and bond forces by an overlap band's particle weight (forces.h).
    void
    set_blend(const BlendZone &zone)
    {
      blend_        = zone;
      blend_active_ = zone.r_outer > zone.r_inner;
    }
    const BlendZone *
    blend() const
    {
      return blend_active_ ? &blend_ : nullptr;
    }

    /**
     * @brief Moves every owned ball by du(record) in one kinematic step: the contact and bond
     * laws see the increment (their shear and bond histories follow it), the velocities are
     * kept. Used to apply an elastic predictor (e.g. of an excavation stage) to a packing.
     * A tethered ball takes its anchor along. Counts as one step.
     */
    void
    displace(const std::function<Vec2(const Balls::Record &)> &du);

    /// Contact forces at the current positions without moving and without a law increment
    /// (after a removal, to read the forces that the remaining balls now miss). Leaves
    /// balls().f set.
    void
    refresh_forces();

    /// Sum over all ranks of the contact force on a ball (by global id) in the last step.
    Vec2
    contact_force(BallId id) const;
    /// Applies a constant external force to a ball (by global id), e.g. a creep load.
    void
    set_external_force(BallId id, const Vec2 &f);

    /// Sets the velocity of the given dofs of a ball (by global id) and fixes them.
    void
    prescribe_velocity(BallId id, std::uint8_t dofs, const Vec2 &v, double omega = 0);

    /**
     * @brief Checkpoint (dem/checkpoint.cc): every piece of state the following steps
     * read. Collective; rank 0 writes to `out` (the other ranks' `out` is not used).
     *
     * Contents, per rank: the owned balls as Balls::Record in local order (adding a field to
     * Record, record() and push_back() checkpoints it too: nothing to change here) with their
     * last forces and moments, the positions at the last Verlet build, the contact states in
     * list order (keyed by PairKey; every law's State, Kelvin and Burgers internal variables
     * included), the ball-wall states, the bond model (its index in BondModel and its law)
     * and its bonds' states (every model's State: forces, strengths, a flat joint's elements),
     * the cracks,
     * the walls (servo state included), step, time, dt, the energy accumulators and the slab
     * cuts. Resuming rebuilds the ghosts and the pair list at the build positions, so the list
     * and the rebuild schedule are those of an uninterrupted run: the resumed run is bitwise
     * identical to it.
     */
    void
    write_checkpoint(std::ostream &out) const;
    /// Restores a checkpoint written by write_checkpoint() instead of setup() (collective; rank 0
    /// reads `in`). Throws InputError for a checkpoint written on another number of ranks or by
    /// a build with another ball record or contact law.
    void
    read_checkpoint(std::istream &in);

  private:
    template <typename Law, typename Model>
    void
    rebuild(ContactStore<Law> &store, BondStore<Model> &bonds);
    void
    remove_owned(const std::vector<char> &remove, bool keep_history = false);
    /// d with the minimum-image convention on the periodic axes (same operations as the
    /// contact kernel of forces.h, so results do not depend on which copy of a ball is used).
    Vec2
    minimum_image(Vec2 d) const;
    /// Calls visit(i, j, d, F) once over all ranks for every touching ball pair and every bond
    /// (i owned, j owned or ghost): d = x_j - x_i, F the force on j (a contact's rebuilt from
    /// its law's state, a bond's without its moment). The stress measures' walk.
    template <typename Visit>
    void
    visit_pair_forces(Visit &&visit) const;
    template <typename Law, typename Model>
    void
    estimate_time_step(ContactStore<Law> &store, const BondStore<Model> &bonds);
    void
    update_walls();
    /// The bond loop, one for every model.
    template <typename Model>
    void
    compute_bond_forces(BondStore<Model> &store, bool diagnose);
    /// Sets guard_failure_ for the contact in sums_ beyond the overlap guard.
    void
    report_overlap();
    /// Re-forms the bond list after migration and ghosts (from keyed states).
    template <typename Model>
    void
    relink_bonds(BondStore<Model> &store, std::vector<typename BondStore<Model>::Keyed> &keyed);
    /// Links the pending bonds (a resumed checkpoint's) to the current slots, no rebuild.
    void
    link_pending_bonds();
    /// The new bonds' states, exchanged between ranks.
    template <typename Model>
    long
    install_bond_states(BondStore<Model> &store, const BondStrengths &strengths, double gap);

    MPI_Comm                       comm_;
    Domain                         domain_;
    SimulationParameters           prm_;
    std::unique_ptr<Decomposition> decomp_;
    Balls                          balls_;
    std::vector<Balls::Record>     pending_;
    std::vector<Wall>              walls_;

    template <typename Model>
    struct StoresOf;
    template <typename... Laws>
    struct StoresOf<std::variant<Laws...>>
    {
      using type = std::variant<ContactStore<Laws>...>;
    };
    /// One ContactStore per alternative of ContactModel, so a new law is one line in models.h.
    using Stores = typename StoresOf<ContactModel>::type;
    Stores stores_;

    /// A ball's velocities, kept across a force evaluation with other ones.
    struct Motion
    {
      BallId id;
      Vec2   v;
      double omega;
    };
    std::vector<Motion>
    owned_motion() const;
    /// Puts kept motions back: by slot, or by id from all ranks when a rebuild came between.
    void
    restore_motion(const std::vector<Motion> &kept, bool reordered);

    std::vector<Vec2> x_at_build_;
    double            skin_ = 0, reach_ = 0, max_radius_ = 0;
    double            dt_ = 0, dt_crit_ = 0, time_ = 0;
    std::uint64_t     step_ = 0, rebuilds_ = 0;
    bool              need_rebuild_ = true, setup_done_ = false;
    long              bonds_inside_grains_ = 0;
    Diagnostics       diag_;
    double            damping_work_ = 0;
    double    boundary_work_   = 0; ///< the same on every rank (from the fixed-point wall sums)
    double    slip_work_local_ = 0, viscous_work_local_ = 0, bond_break_local_ = 0;
    ForceSums sums_;
    WallSums  wall_sums_;

    /// The bonds, in the store of their model (one model per scene; parallel bonds, none
    /// installed, before the first installation). A model that holds its pair (holds_pair)
    /// keeps the pair out of the contact lists while the bond exists.
    BondStores         bond_stores_;
    bool               contact_released_ = false; ///< a pair held by a bond is free: rebuild
    std::vector<Crack> cracks_;                   ///< cracks recorded by this rank
    long               cracks_local_[3] = {0, 0, 0};
    double             bond_energy_     = 0;
    std::string        guard_failure_;
    BlendZone          blend_;
    bool               blend_active_ = false;

  public:
    // ---- Creep time stepping (dem/creep.h, docs/creep.md)
    /**
     * Steps 1 and 2 of a creep step: every viscoelastic chain of the ball and wall contacts
     * creeps exactly over `dt` at the force it carries, and its series spring loses that creep
     * (f -= K_m du_c, normal force clamped at 0); positions do not move; time += dt. Nothing
     * happens to the chains of a law that does not creep (linear), but the time advances.
     * Bonds that corrode (ParallelBondLaw::corrode, FlatJointLaw::corrode) shrink over `dt`
     * at their present stress; one that then holds more than its strength (a flat-joint
     * element: at the next equilibrium, or left with no bonded part) breaks in an explicit
     * step. Viscous flat joints (FlatJointLaw::Viscosity) creep their elements' chains over
     * `dt` at the forces of the start of the step (FlatJointLaw::creep).
     */
    void
    advance_creep(double dt);
    /**
     * Every loaded viscoelastic chain of the ball and wall contacts at rest at the force it
     * carries (settle_contact in dem/creep.h: u_k = f/K_k, forces and positions unchanged):
     * an assembly in equilibrium stays in equilibrium and its Kelvin units stop creeping, the
     * state of a rock that has carried its load for ever. Nothing for a linear law. The
     * elements of viscous flat joints likewise (FlatJointLaw::settle).
     */
    void
    settle_viscous_units();
    /// The largest relative drop of a contact's force (dem/creep.h, contact_drop) or of a
    /// viscous flat-joint element's (relative to the larger of its force and its Kelvin
    /// units' force, simulation.cc) that advance_creep(dt) would cause (all ranks), without
    /// changing anything; `losses_only`: decreases of the force only.
    double
    max_creep_drop(double dt, bool losses_only = false) const;
    /// The longest creep step in which no bond loses more than `fraction` of its radius to
    /// stress corrosion at its present rate (dem/bond/parallel_bond.h; a flat-joint element
    /// of its length, dem/bond/flat_joint.h), all ranks; HUGE_VAL
    /// if no bond corrodes. Collective.
    double
    max_corrosion_step(double fraction) const;
    /// The bonds whose tensile stress is above the activation stress (they corrode; flat
    /// joints: their elements that corrode), all ranks. Collective.
    long
    corroding_bonds() const;
    /// Whether the installed bonds corrode in the creep steps (same on every rank).
    bool
    bonds_corrode() const;
    /// Whether the installed bonds creep in the creep steps (viscous flat joints; same on
    /// every rank).
    bool
    bonds_creep() const;
    /// Forces of all touching contacts (ball-ball once, ball-wall) and intact bonds, on rank 0,
    /// sorted by (key, bond); empty elsewhere. Collective.
    std::vector<KeyedForce>
    gather_pair_forces() const;
  };

  template <typename Predicate>
  long
  Simulation::remove_balls(Predicate remove, const bool keep_history)
  {
    if (keep_history)
      {
        // Balls on their owners first (a rebuild migrates and renumbers the slots that the
        // flags below refer to).
        need_rebuild_ = true;
        detect_contacts();
      }
    const std::vector<int> counts = contact_counts();
    std::vector<char>      flag(balls_.n_owned, 0);
    long                   n = 0, total = 0;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (remove(balls_.record(i), counts[i]))
        {
          flag[i] = 1;
          ++n;
        }
    remove_owned(flag, keep_history);
    MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, comm_);
    return total;
  }
} // namespace cairn::dem
