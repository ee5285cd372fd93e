#pragma once

#include "dem/random.h"

namespace cairn
{
  using dem::Random;
} // namespace cairn
