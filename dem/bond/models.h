#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "../neighbor_search.h"
#include "contact_bond.h"
#include "flat_joint.h"
#include "parallel_bond.h"

namespace cairn::dem
{
  /**
   * @brief The bond models a scene can install; the one extension point for a new model.
   *
   * A new model: one header shaped like ParallelBondLaw, one alternative here (and, for the
   * parameter file, one line in the parameter factory, cases/driver/dem_parameters.cc). The
   * bond loop (Simulation::compute_bond_forces), the rebuild, the installation and the
   * checkpoints are instantiated once per alternative; std::visit happens once per step,
   * outside the loop. A model provides:
   *   name, holds_pair                 its name; whether its pair leaves the contact lists
   *                                    while the bond exists (the bond is then the whole
   *                                    interaction; the pair comes back as a fresh contact at
   *                                    the rebuild after the bond is gone)
   *   State                            per-bond state: trivially copyable (sent between ranks
   *                                    and checkpointed byte by byte), with the force fn
   *                                    (compression positive), fs (on b along t) and the
   *                                    moment m on b that the loop applies
   *   Section section(ra, rb)          per-bond constants of the radii, computed when the
   *                                    bond is linked to its balls (at every rebuild)
   *   State install(rng, strengths, pair)      a new bond's state
   *   bool step(section, motion, state, report) the kernel: one step; report(BondBreak)
   *                                    for each crack; true when the bond is gone
   *   translational_stiffness(section), rotational_stiffness(section, r)   critical step
   *   stored_energy(ra, rb, state)     elastic energy (J)
   *   released_normal_stiffness()      (holds_pair only) the normal stiffness of the contact
   *                                    that a pair is again in the step its bond is gone
   * and optionally, for a bond whose section changes with its state (bond_section below):
   *   Section section(ra, rb, state)   the section of a bond in that state
   *   corrodes(), corrosion_step(section, state, fraction), corroding(section, state),
   *   corrode(ra, rb, dt, section, state)
   *                                    stress corrosion in the creep steps (ParallelBondLaw,
   *                                    FlatJointLaw; Simulation::advance_creep,
   *                                    max_corrosion_step, corroding_bonds)
   *   viscous(), creep_step(dt), creep(step, section, state, state at the start),
   *   settle(section, state)           viscous bonds in the creep steps (FlatJointLaw;
   *                                    Simulation::advance_creep, settle_viscous_units;
   *                                    max_creep_drop reads FlatJointLaw's element_force,
   *                                    element_creep and shear_spring)
   */
  using BondModel = std::variant<ParallelBondLaw,
                                 ContactBondLaw,
                                 FlatJointLaw,
                                 ElasticFlatJointLaw2,
                                 ElasticFlatJointLaw,
                                 FlatJointLaw2>;

  /**
   * The model that stores the flat joints of law `law`: the smallest state layout that holds
   * its interfaces (dem/bond/flat_joint.h, BasicFlatJointLaw): 2 element slots for N <= 2, 8
   * otherwise; elastic elements (32 B) unless it corrodes or creeps (64 B). A state is copied
   * byte by byte through migration, relinking, installation and checkpoints, so its size is
   * the bonds' memory: 120 B a joint for 2 elastic elements, 568 B for FlatJointLaw's 8
   * elements that may corrode and creep. Every layout does the same arithmetic.
   */
  inline BondModel
  flat_joint_model(const FlatJointLaw &law)
  {
    const bool two = law.elements <= 2;
    if (!law.corrodes() && !law.viscous())
      return two ? BondModel(with_layout<ElasticFlatJointLaw2>(law)) :
                   BondModel(with_layout<ElasticFlatJointLaw>(law));
    return two ? BondModel(with_layout<FlatJointLaw2>(law)) : BondModel(law);
  }

  /// The bonds of one model: the law, the bonds linked to their balls' slots, their keys.
  template <typename Model>
  struct BondStore
  {
    using State   = typename Model::State;
    using Section = typename Model::Section;
    static_assert(std::is_trivially_copyable_v<State>,
                  "a bond's state is sent between ranks and checkpointed byte by byte");
    static constexpr bool holds_pair = Model::holds_pair;

    struct Bond
    {
      std::uint32_t i, j; ///< local slots of the smaller and the larger id
      State         s;
      /// The section's constants, computed when the bond is linked to its slots (every
      /// rebuild; radii and the bond law change only before one): the divisions they need
      /// are saved in every step (the bond loop is division bound).
      Section sec;
    };
    using Keyed = std::pair<PairKey, State>;

    Model                law;
    std::vector<Bond>    bonds;
    std::vector<PairKey> keys; ///< keys[k] names bonds[k]
    /// Bonds to link at the next rebuild (new ones, or kept across a removal of balls).
    std::vector<Keyed> pending;

    bool
    empty() const
    {
      return bonds.empty() && pending.empty();
    }
  };

  /// One BondStore per alternative of BondModel.
  template <typename Model>
  struct BondStoresOf;
  template <typename... Models>
  struct BondStoresOf<std::variant<Models...>>
  {
    using type = std::variant<BondStore<Models>...>;
  };
  using BondStores = typename BondStoresOf<BondModel>::type;

  namespace detail
  {
    template <typename Model, typename = void>
    struct has_state_section : std::false_type
    {};
    template <typename Model>
    struct has_state_section<
      Model,
      std::void_t<decltype(std::declval<const Model &>()
                             .section(0.0, 0.0, std::declval<const typename Model::State &>()))>>
      : std::true_type
    {};
    template <typename Model, typename = void>
    struct has_corrosion : std::false_type
    {};
    template <typename Model>
    struct has_corrosion<Model, std::void_t<decltype(std::declval<const Model &>().corrodes())>>
      : std::true_type
    {};
    template <typename Model, typename = void>
    struct has_viscosity : std::false_type
    {};
    template <typename Model>
    struct has_viscosity<Model, std::void_t<decltype(std::declval<const Model &>().viscous())>>
      : std::true_type
    {};
  } // namespace detail

  namespace detail
  {
    template <typename Section, typename = void>
    struct has_rbar : std::false_type
    {};
    template <typename Section>
    struct has_rbar<Section, std::void_t<decltype(std::declval<const Section &>().rbar)>>
      : std::true_type
    {};
  } // namespace detail

  /// A section's half width Rbar (m), 0 for a section without one (a contact bond's).
  template <typename Section>
  double
  section_radius(const Section &s)
  {
    if constexpr (detail::has_rbar<Section>::value)
      return s.rbar;
    else
      return 0.0;
  }

  /// Whether bonds of this model can corrode (stress corrosion in the creep steps).
  template <typename Model>
  inline constexpr bool can_corrode = detail::has_corrosion<Model>::value;

  /// Whether bonds of this model can creep (viscous elements in the creep steps).
  template <typename Model>
  inline constexpr bool can_creep = detail::has_viscosity<Model>::value;

  /// The section of a bond in state st: its model's section(ra, rb, st) if it has one (a
  /// section that changes with the state, e.g. a corroded parallel bond), else section(ra, rb).
  template <typename Model>
  typename Model::Section
  bond_section(const Model &law, double ra, double rb, const typename Model::State &st)
  {
    if constexpr (detail::has_state_section<Model>::value)
      return law.section(ra, rb, st);
    else
      return law.section(ra, rb);
  }

  inline std::string
  bond_model_name(const BondModel &m)
  {
    return std::visit([](const auto &law) { return std::string(law.name); }, m);
  }

  namespace detail
  {
    template <typename Variant, std::size_t... I>
    bool
    emplace_alternative(Variant &v, std::size_t index, std::index_sequence<I...>)
    {
      return ((index == I ? (v.template emplace<I>(), true) : false) || ...);
    }
  } // namespace detail

  /// Makes alternative `index` of v (default-constructed) current; false if there is none.
  template <typename... T>
  bool
  emplace_alternative(std::variant<T...> &v, std::size_t index)
  {
    return detail::emplace_alternative(v, index, std::index_sequence_for<T...>{});
  }
} // namespace cairn::dem
