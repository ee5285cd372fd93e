#pragma once

#include <string>
#include <variant>

#include "linear.h"

namespace cairn::dem
{
  /**
   * @brief The contact laws a scene can choose; the one extension point for a new law.
   *
   * A new law: one header shaped like LinearLaw, one alternative here, one line in the
   * parameter factory (cases/driver/dem_parameters.cc). The force loops are instantiated once per
   * alternative; std::visit happens once per step, outside the loops.
   */
  using ContactModel = std::variant<LinearLaw>;

  inline std::string model_name(const ContactModel &m)
  {
    return std::visit([](const auto &law) { return std::string(law.name); }, m);
  }
} // namespace cairn::dem
