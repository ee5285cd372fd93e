// The depth of a notch read from crack records (coupling/analysis/notch_depth.h, the tunnel's depth
// of failure) against depths worked out by hand for crack fields of known shape: cracks laid at a
// uniform density rho over a band of a sector (a point set of equal-area cells, so that a
// window's count is rho times its area to within one row of cells), with a window counted as
// failed at rho_f = rho / 4.
//
// For a notch a <= r < d the outermost failed window's inner edge r0 solves
// rho (d^2 - r0^2) = rho_f ((r0 + w)^2 - r0^2), i.e. with f = rho_f / rho,
// r0* = -f w + sqrt(f^2 w^2 - f w^2 + d^2), and the depth is r0 + w for the last window start
// r0 <= r0* on the grid a + j s. Tolerances: one step s (the grid of window starts) plus the
// point set's row spacing (0.014 m here: one row of cells is the count's resolution).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coupling/analysis/notch_depth.h"

using namespace cairn::coupling;
using cairn::dem::BondFailure;
using cairn::dem::Crack;

namespace
{
  constexpr double a = 13, w = 0.4, half = 15 * M_PI / 180, axis = M_PI / 2;
  constexpr double rho = 400, rho_f = 100, f = rho_f / rho; // cracks per m^2
  constexpr int    cells_theta = 40; // cells across the sector: row spacing ~ 0.014 m at r = 13 m

  /// Cracks at density rho over r_lo <= r < r_hi within the sector |theta - centre| <= half.
  void
  add_band(std::vector<Crack> &cracks, double r_lo, double r_hi, double centre)
  {
    const double d_r2 =
      cells_theta / (rho * half); // r^2 step of one row of cells (area = cells / rho)
    for (double r2 = r_lo * r_lo + 0.5 * d_r2; r2 < r_hi * r_hi; r2 += d_r2)
      for (int i = 0; i < cells_theta; ++i)
        {
          const double t = centre - half + (i + 0.5) * 2 * half / cells_theta, r = std::sqrt(r2);
          cracks.push_back(
            {0, 0.0, r * std::cos(t), r * std::sin(t), 0.0, 0.0, BondFailure::tension, 0, 1});
        }
  }

  NotchDepthParameters
  parameters(double step)
  {
    return {a, a + 10, axis, half, w, step, rho_f};
  }

  double
  expected_depth(double d, double step)
  {
    const double r0 = -f * w + std::sqrt(f * f * w * w - f * w * w + d * d);
    return a + std::floor((r0 - a) / step + 1e-9) * step + w;
  }

  constexpr double row = 0.014; // the point set's row spacing near r = 14 m (m)
} // namespace

TEST(NotchDepth, FollowsTheNotchEdgeWithinOneStep)
{
  const double s = 0.05;
  for (const double d : {13.6, 14.0, 14.1, 14.23, 14.37, 15.0})
    {
      std::vector<Crack> cracks;
      add_band(cracks, a, d, axis);
      const auto depth = notch_depths(cracks, parameters(s));
      EXPECT_NEAR(depth[0], expected_depth(d, s), s + row) << "notch edge d = " << d;
      EXPECT_DOUBLE_EQ(depth[1], a) << "no crack on the invert's side";
    }
}

TEST(NotchDepth, FixedRingsMoveInJumpsOfTheirWidth)
{
  // step = width: rings anchored at the wall (the summary's depth_of_failure_ratio_rings). The
  // depth is a whole number of rings, the analytic one rounded down to the ring grid: moving
  // the notch's edge by a quarter ring moves it by 0 or by w; the sliding windows move by the
  // quarter.
  double previous_rings = 0, previous_sliding = 0;
  for (int k = 0; k < 6; ++k)
    {
      const double       d = 13.95 + 0.1 * k; // r0* 0.05 m from the ring grid's points
      std::vector<Crack> cracks;
      add_band(cracks, a, d, axis);
      const double rings   = notch_depths(cracks, parameters(w))[0];
      const double sliding = notch_depths(cracks, parameters(w / 8))[0];
      const double n_rings = (rings - a) / w;
      EXPECT_NEAR(n_rings, std::round(n_rings), 1e-9);
      EXPECT_NEAR(rings, expected_depth(d, w), w / 8 + row) << "d = " << d;
      if (k > 0)
        {
          const double jump = rings - previous_rings;
          EXPECT_TRUE(std::abs(jump) < 1e-9 || std::abs(jump - w) < 1e-9) << "d = " << d;
          EXPECT_NEAR(sliding - previous_sliding, 0.1, w / 8 + row) << "d = " << d;
        }
      previous_rings   = rings;
      previous_sliding = sliding;
    }
}

TEST(NotchDepth, BridgesAnIntactStretchOfOneWindowWidth)
{
  // Two bands at 400 / m^2 (f = 1/4), the inner one a <= r < 13.8 m, the outer one 0.8 m wide
  // beyond an intact gap g. Failed windows reach (1 - f) w = 0.3 m past each band's edge, so
  // their union leaves an intact stretch of g - 0.6 m: bridged when that is at most w, i.e.
  // for g <= 1.0 m (to within a step and a row).
  const double s = 0.05;
  for (const double g : {0.8, 0.9, 1.1, 1.3})
    {
      std::vector<Crack> cracks;
      add_band(cracks, a, a + 0.8, axis);
      add_band(cracks, a + 0.8 + g, a + 1.6 + g, axis);
      const double depth  = notch_depths(cracks, parameters(s))[0];
      const double inner  = expected_depth(a + 0.8, s);
      const double outer  = expected_depth(a + 1.6 + g, s);
      const double expect = g <= 1.0 ? outer : inner;
      EXPECT_NEAR(depth, expect, s + row) << "gap " << g << " m";
    }
}

TEST(NotchDepth, TheTwoNotchesAndTheirSectorsApart)
{
  // The crown's notch along the axis, the invert's opposite, each read in its own +-15 degree
  // sector; cracks at 45 degrees off the axis (the side walls' corners) and scattered ones
  // below the failed density are not a notch.
  std::vector<Crack> cracks;
  add_band(cracks, a, 14.0, axis);
  add_band(cracks, a, 13.6, axis + M_PI);
  add_band(cracks, a, 16.0, axis + M_PI / 4 + 0.01 + half);
  for (int k = 0; k < 20; ++k) // 20 cracks spread over 3 m of the crown's sector: 2.5 per m^2
    cracks.push_back(
      {0, 0.0, 0.1 * std::sin(0.3 * k), 14.5 + 0.15 * k, 0.0, 0.0, BondFailure::shear, 0, 1});
  const auto depth = notch_depths(cracks, parameters(0.05));
  EXPECT_NEAR(depth[0], expected_depth(14.0, 0.05), 0.05 + row);
  EXPECT_NEAR(depth[1], expected_depth(13.6, 0.05), 0.05 + row);
}
