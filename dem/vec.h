#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace cairn::dem
{
  /// A 2-vector (position, velocity, force) in the plane of the model.
  using Vec2 = Eigen::Matrix<double, 2, 1>;

  /// Global ball id: stable over the whole run, on every rank.
  using BallId = std::int64_t;

  /// The vector rotated by +90 degrees: the contact tangent t = perp(n).
  inline Vec2
  perp(const Vec2 &a)
  {
    return Vec2(-a.y(), a.x());
  }

  /// z component of the 2D cross product a x b.
  inline double
  cross(const Vec2 &a, const Vec2 &b)
  {
    return a.x() * b.y() - a.y() * b.x();
  }
} // namespace cairn::dem
