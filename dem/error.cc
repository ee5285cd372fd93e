#include "error.h"

#include <sstream>

namespace cairn
{
  std::string
  format_number(const double v)
  {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  void
  require_positive(const std::string &name, const double value)
  {
    if (!(value > 0))
      throw InputError(name + ": must be positive, got " + format_number(value));
  }

  void
  require_non_negative(const std::string &name, const double value)
  {
    if (!(value >= 0))
      throw InputError(name + ": must not be negative, got " + format_number(value));
  }

  void
  require_in_half_open(const std::string &name,
                       const double       value,
                       const double       lo,
                       const double       hi)
  {
    if (!(value > lo && value <= hi))
      throw InputError(name + ": must be in (" + format_number(lo) + ", " + format_number(hi) +
                       "], got " + format_number(value));
  }
} // namespace cairn
