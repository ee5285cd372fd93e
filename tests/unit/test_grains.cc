// The grains of a grain-based material (dem/bond/grains.h): the grain of a point is the
// nearest seed of the jittered grid, checked against a brute-force search over every seed of a
// large window; the grains tile the plane with mean area h^2. (A bond inside a grain and one
// across a boundary, pulled apart: test_parallel_bond.cc.)
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "dem/bond/grains.h"

using namespace cairn::dem;

namespace
{
  Grains
  grains(double h, std::uint64_t seed)
  {
    Grains g;
    g.size = h;
    g.seed = seed;
    return g;
  }
} // namespace

TEST(Grains, GrainIsTheNearestSeedOfAllSquares)
{
  // Brute force: every seed of the 41 x 41 squares around the origin. The points lie within
  // 6 h of the origin, so their nearest seed (within sqrt(2) h) is among them.
  const double h = 0.37;
  const Grains g = grains(h, 5);
  Random       rng(3);
  for (int k = 0; k < 2000; ++k)
    {
      const Vec2    x(rng.uniform(-6 * h, 6 * h), rng.uniform(-6 * h, 6 * h));
      double        best = INFINITY;
      std::uint64_t key  = 0;
      for (int j = -20; j <= 20; ++j)
        for (int i = -20; i <= 20; ++i)
          if (const double d2 = (g.seed_point(i, j) - x).squaredNorm(); d2 < best)
            {
              best = d2;
              key  = Grains::key(i, j);
            }
      ASSERT_EQ(g.grain_of(x), key) << "at (" << x.x() << ", " << x.y() << ")";
    }
}

TEST(Grains, SeedsLieInTheirSquaresAndDependOnTheSeed)
{
  const double h = 2.0;
  const Grains a = grains(h, 1), b = grains(h, 2);
  int          same = 0;
  for (int j = -5; j < 5; ++j)
    for (int i = -5; i < 5; ++i)
      {
        const Vec2 p = a.seed_point(i, j);
        EXPECT_GE(p.x(), i * h);
        EXPECT_LT(p.x(), (i + 1) * h);
        EXPECT_GE(p.y(), j * h);
        EXPECT_LT(p.y(), (j + 1) * h);
        same += (p - b.seed_point(i, j)).norm() < 1e-12;
      }
  EXPECT_EQ(same, 0);
}

TEST(Grains, MeanGrainAreaIsTheSquareOfTheSize)
{
  // The cells of the 40 x 40 squares' seeds, sampled on a grid of spacing h/10 over the
  // squares and 2 h around them (a cell lies within sqrt(2) h of its seed's square, so every
  // cell is sampled whole). The cells of all seeds tile the plane, one seed per square, so a
  // cell's expected area is h^2; the 1600 cells' union differs from the 40 h square by its
  // jagged boundary, a sum of about 160 boundary cells' independent excesses of order 0.3 h^2
  // each: a standard deviation of about 4 h^2, 0.25 % of the mean (20 seeds of this set-up
  // gave 0.15 % r.m.s.; on 144 cells the estimate is 1.4 %, too coarse a test). The sampling's
  // error is a few points of (h/10)^2 per boundary cell, far below that. 1 % is four of the
  // estimated deviations.
  const double                  h = 1.0, ds = h / 10;
  const int                     n = 40;
  const Grains                  g = grains(h, 9);
  std::map<std::uint64_t, long> points;
  const int                     m = (n + 4) * 10;
  for (int iy = 0; iy < m; ++iy)
    for (int ix = 0; ix < m; ++ix)
      ++points[g.grain_of(Vec2(-2 * h + (ix + 0.5) * ds, -2 * h + (iy + 0.5) * ds))];
  long inside = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      {
        // Every cell is non-empty: a seed lies in its own cell.
        EXPECT_GT(points[Grains::key(i, j)], 0);
        inside += points[Grains::key(i, j)];
      }
  const double mean_area = inside * ds * ds / (n * n);
  EXPECT_NEAR(mean_area, h * h, 0.01 * h * h);
}
