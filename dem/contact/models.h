#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "linear.h"
#include "viscoelastic.h"

namespace cairn::dem
{
  /**
   * @brief The contact laws a scene can choose; the one extension point for a new law.
   *
   * A new law: one header shaped like LinearLaw, one alternative here, one line in the
   * parameter factory (cases/driver/dem_parameters.cc). The force loops are instantiated once per
   * alternative; std::visit happens once per step, outside the loops.
   */
  using ContactModel = std::variant<LinearLaw, KelvinLaw, BurgersLaw>;

  /// Laws whose update depends on the step (viscoelastic) precompute their coefficients.
  template <typename Law, typename = void>
  struct has_time_step : std::false_type
  {};
  template <typename Law>
  struct has_time_step<Law, std::void_t<decltype(std::declval<Law &>().set_time_step(1.0))>>
    : std::true_type
  {};

  /// The normal and shear force a contact carries, rebuilt from its state (for averages).
  inline double
  contact_normal_force(const LinearLaw &law, const LinearLaw::State &, double u)
  {
    return law.kn * u;
  }
  inline double
  contact_shear_force(const LinearLaw &, const LinearLaw::State &s)
  {
    return s.fs;
  }
  template <typename Law>
  double
  contact_normal_force(const Law &, const typename Law::State &s, double)
  {
    return s.normal.f > 0 ? s.normal.f : 0.0; // a fresh Kelvin state is marked by f < 0
  }
  template <typename Law>
  double
  contact_shear_force(const Law &, const typename Law::State &s)
  {
    return -s.shear.f;
  }

  inline std::string
  model_name(const ContactModel &m)
  {
    return std::visit([](const auto &law) { return std::string(law.name); }, m);
  }
} // namespace cairn::dem
