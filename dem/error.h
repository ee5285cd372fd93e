#pragma once

#include <stdexcept>
#include <string>

namespace cairn
{
  /**
   * @brief Something the user can fix: a bad parameter value, a missing file, an impossible scene.
   *
   * The message is one line and starts with what is wrong ("Contact/normal stiffness: must be
   * positive, got -1"); the driver prints it as `cairn: error: <message>` and exits with code 2.
   */
  class InputError : public std::invalid_argument
  {
  public:
    explicit InputError(const std::string &what)
      : std::invalid_argument(what)
    {}
  };

  /// Throws InputError("<name>: must be positive, got <value>") unless value > 0.
  void
  require_positive(const std::string &name, double value);
  /// Throws InputError unless value >= 0.
  void
  require_non_negative(const std::string &name, double value);
  /// Throws InputError("<name>: must be in (lo, hi], got <value>") unless lo < value <= hi.
  void
  require_in_half_open(const std::string &name, double value, double lo, double hi);
  /// The number as an error message shows it (6 significant digits).
  std::string
  format_number(double value);
} // namespace cairn
