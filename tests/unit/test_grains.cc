// The grains of a grain-based material (dem/bond/grains.h): the grain of a point is the
// nearest seed of the jittered grid, checked against a brute-force search over every seed of a
// large window; the grains tile the plane with mean area h^2; and a bond whose balls lie in one
// grain breaks at the factored strength, one across a boundary at the drawn one.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <map>

#include "dem/bond/grains.h"
#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn::dem;
using namespace cairn::dem::test;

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

namespace
{
  constexpr double R = 0.2, gap = 1e-6, E = 20e9, sigma_c = 30e6, dt = 1e-5;

  /// Two parallel-bonded balls pulled apart at speed v (prescribed): the step at which the
  /// bond breaks, with the grains g, and the bonds the installation counted inside grains.
  std::pair<long, long>
  break_step(const Grains &g, double v, long max_steps)
  {
    const LinearLaw law = linear_law(1e8, 1e8, 0.5);
    Simulation      sim(MPI_COMM_WORLD, box(2), undamped(dt), law, law);
    BallPair        pair = ball_pair(R, gap);
    pair.a.fixity = pair.b.fixity = dof_all;
    pair.b.v                      = Vec2(v, 0);
    add_pair(sim, pair);
    ParallelBondLaw bond;
    bond.modulus           = E;
    bond.stiffness_ratio   = 2.0;
    bond.radius_multiplier = 1.0;
    BondStrengths s;
    s.tensile_mean = sigma_c;
    s.shear_mean   = sigma_c;
    s.grains       = g;
    EXPECT_EQ(sim.install_bonds(bond, s, 2 * gap), 1);
    for (long k = 0; k < max_steps; ++k)
      {
        sim.cycle(1);
        if (sim.diagnostics().cracks_tension > 0)
          return {k + 1, sim.bonds_inside_grains()};
      }
    return {-1, sim.bonds_inside_grains()};
  }
} // namespace

TEST(Grains, BondInsideAGrainBreaksAtTheFactoredStrength)
{
  // Pure tension (as ParallelBond.PureTensionBreaksAtTheTensileStrength): dF_n = kn A v dt
  // per step, failure when F_n / A reaches the bond's strength, n* = ceil(sigma A / inc).
  const double A = 2 * R, kn = E / (2 * R), v = 6e-4, inc = kn * A * v * dt;
  const double factor = 3.0;
  // One grain over both balls: grains of 100 m are far larger than the pair; the centres
  // (+-0.2 m) are in one cell unless a boundary passes between them, which the assertion
  // rules out for this seed.
  Grains one          = grains(100.0, 4);
  one.strength_factor = factor;
  ASSERT_EQ(one.grain_of(Vec2(-R, 0)), one.grain_of(Vec2(R, 0)));
  const long n_in = static_cast<long>(std::ceil(factor * sigma_c * A / inc));
  const auto in   = break_step(one, v, 2 * n_in);
  EXPECT_EQ(in.second, 1);
  EXPECT_LE(std::abs(in.first - n_in), 1);
  // Grains of 0.1 m: the two centres, 0.4 m apart, are in different grains (a cell lies
  // within sqrt(2) 0.1 m of its seed, so no cell spans 0.4 m); the bond breaks at the drawn
  // strength.
  Grains small          = grains(0.1, 4);
  small.strength_factor = factor;
  ASSERT_NE(small.grain_of(Vec2(-R - gap / 2, 0)), small.grain_of(Vec2(R + gap / 2, 0)));
  const long n_out = static_cast<long>(std::ceil(sigma_c * A / inc));
  const auto out   = break_step(small, v, 2 * n_in);
  EXPECT_EQ(out.second, 0);
  EXPECT_LE(std::abs(out.first - n_out), 1);
}
