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

    Vec2
    inward_normal() const
    {
      return perp(p1 - p0).normalized();
    }
    double
    length() const
    {
      return (p1 - p0).norm();
    }
    /// Compressive normal force of the balls on the wall (N).
    double
    normal_force() const
    {
      return -force.dot(inward_normal());
    }

    /**
     * Contact geometry of a point with the wall: the distance along the normal `n` that points
     * from the wall to the point. Over the segment the wall is one-sided: n is the inward
     * normal and the distance is signed, so a ball pushed past the wall line is pushed back,
     * never out through it; beyond the ends, the distance to the nearer end.
     */
    double
    distance(const Vec2 &p, Vec2 &n) const
    {
      const Vec2   e  = p1 - p0;
      const double l2 = e.squaredNorm();
      const double s  = l2 > 0 ? (p - p0).dot(e) / l2 : 0.0;
      if (s >= 0 && s <= 1)
        {
          n = inward_normal();
          return (p - p0).dot(n);
        }
      const Vec2   d    = p - (s < 0 ? p0 : p1);
      const double dist = d.norm();
      n                 = dist > 0 ? Vec2(d / dist) : inward_normal();
      return dist;
    }

    /// Closest point of the segment to p.
    Vec2
    closest_point(const Vec2 &p) const
    {
      const Vec2   e  = p1 - p0;
      const double l2 = e.squaredNorm();
      double       s  = l2 > 0 ? (p - p0).dot(e) / l2 : 0.0;
      s               = s < 0 ? 0 : (s > 1 ? 1 : s);
      return p0 + s * e;
    }
  };
} // namespace cairn::dem
