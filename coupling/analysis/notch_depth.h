#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "dem/bond/parallel_bond.h"

namespace cairn::coupling
{
  /// Where and how a notch's depth is read from the crack records (`notch_depths`).
  struct NotchDepthParameters
  {
    double radius;          ///< the opening's radius a, centred on the origin (m)
    double outer_radius;    ///< no window reaches beyond this radius (m)
    double axis;            ///< direction of the first notch (rad); the second is opposite
    double half_angle;      ///< each notch's sector: |theta - axis| <= half_angle (rad)
    double window;          ///< radial width of a window, w (m)
    double step;            ///< distance between successive windows' inner edges (m), <= w
    double failed_per_area; ///< cracks per unit area at which a window counts as failed (1/m^2)
  };

  /**
   * @brief The depths (radius of the failed zone's outer edge, m) of the two notches of a
   * circular opening: along `axis` and opposite it (the crown and the invert for horizontal
   * sigma_1, measured separately as notch depths are in the field).
   *
   * Within a notch's sector, windows a + j s <= r < a + j s + w (j = 0, 1, ...) are tested; a
   * window is failed when its cracks reach `failed_per_area` times its area. The notch reaches
   * the outer edge of the outermost failed window that connects to the wall through failed
   * windows, an intact stretch of up to one window width being bridged (the wall counts as a
   * failed window ending at r = a). With s = w the windows are rings of a fixed grid anchored at
   * the wall, whose depth moves in jumps of w; with s < w the depth moves with the cracks in
   * steps of s (a notch edge moved by delta moves the depth by delta, to within s).
   */
  inline std::array<double, 2>
  notch_depths(const std::vector<dem::Crack> &cracks, const NotchDepthParameters &p)
  {
    const double                       a = p.radius, w = p.window, s = p.step;
    std::array<std::vector<double>, 2> r_side; // crack radii in each notch's sector
    for (const auto &c : cracks)
      {
        const double d = std::remainder(std::atan2(c.y, c.x) - p.axis, 2 * M_PI);
        const int    side =
          std::abs(d) <= p.half_angle ? 0 : (M_PI - std::abs(d) <= p.half_angle ? 1 : -1);
        if (side >= 0)
          r_side[side].push_back(std::max(a, std::hypot(c.x, c.y))); // the wall's rough edge: at a
      }
    std::array<double, 2> depth = {{a, a}};
    const double          tol   = 1e-9 * w; // window edges on the grid, not between its points
    for (int side = 0; side < 2; ++side)
      {
        double last = a - w; // the wall: a failed window ending at a
        for (int j = 0;; ++j)
          {
            const double r0 = a + j * s, r1 = r0 + w;
            if (r1 > p.outer_radius + tol || r0 > last + 2 * w + tol)
              break;
            int n = 0;
            for (const double r : r_side[side])
              n += (r >= r0 && r < r1);
            const double area =
              p.half_angle * (r1 * r1 - r0 * r0); // 2 half_angle x (r1^2 - r0^2) / 2
            if (n >= p.failed_per_area * area)
              {
                last        = r0;
                depth[side] = r1;
              }
          }
      }
    return depth;
  }
} // namespace cairn::coupling
