#include "error.h"

#include <sstream>

namespace cairn
{
  namespace
  {
    std::string number(double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }
  } // namespace

  void require_positive(const std::string &name, const double value)
  {
    if (!(value > 0))
      throw InputError(name + ": must be positive, got " + number(value));
  }

  void require_non_negative(const std::string &name, const double value)
  {
    if (!(value >= 0))
      throw InputError(name + ": must not be negative, got " + number(value));
  }
} // namespace cairn
