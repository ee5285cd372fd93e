#pragma once

#include <cmath>

#include "vec.h"

namespace cairn::dem
{
  /**
   * @brief A wall: a line segment p0-p1 that balls touch from either side.
   *
   * It moves with a prescribed velocity, or, with `servo` on, along its inward normal so that
   * the normal force of the balls on it approaches `target_force` (REFERENCE.md 3.2):
   * v = G (F_target - F_measured), G = alpha / (K_c dt), K_c the summed normal stiffness of its
   * contacts, |v| <= max_speed. The inward normal is p1 - p0 turned by +90 degrees: a floor drawn
   * from left to right pushes up.
   */
  struct Wall
  {
    Vec2 p0 = Vec2::Zero(), p1 = Vec2::Zero();
    Vec2 velocity = Vec2::Zero();

    bool   servo        = false;
    double target_force = 0.0; ///< N (per unit thickness), compression positive
    double servo_alpha  = 0.8;
    double max_speed    = 1.0; ///< m/s

    // Measured in the last step (sums over all ranks).
    Vec2   force             = Vec2::Zero(); ///< force of the balls on the wall (N)
    double contact_stiffness = 0.0;          ///< sum of k_n of its contacts (N/m)
    long   contacts          = 0;

    Vec2 inward_normal() const { return perp(p1 - p0).normalized(); }
    double length() const { return (p1 - p0).norm(); }
    /// Compressive normal force of the balls on the wall (N).
    double normal_force() const { return -force.dot(inward_normal()); }

    /// Closest point of the segment to p.
    Vec2 closest_point(const Vec2 &p) const
    {
      const Vec2   e  = p1 - p0;
      const double l2 = e.squaredNorm();
      double       s  = l2 > 0 ? (p - p0).dot(e) / l2 : 0.0;
      s               = s < 0 ? 0 : (s > 1 ? 1 : s);
      return p0 + s * e;
    }
  };
} // namespace cairn::dem
