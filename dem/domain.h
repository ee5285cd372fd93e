#pragma once

#include <array>

#include "vec.h"

namespace cairn::dem
{
  /**
   * @brief The box the balls live in: [lo, hi) per axis, each axis periodic or not.
   *
   * A periodic axis wraps positions and uses the minimum-image convention for contacts; a
   * non-periodic axis only bounds the initial positions (walls keep the balls in).
   */
  struct Domain
  {
    Vec2                lo = Vec2::Zero();
    Vec2                hi = Vec2::Zero();
    std::array<bool, 2> periodic{{false, false}};

    double
    length(int d) const
    {
      return hi[d] - lo[d];
    }
    bool
    contains(const Vec2 &p) const
    {
      return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
    }
  };
} // namespace cairn::dem
