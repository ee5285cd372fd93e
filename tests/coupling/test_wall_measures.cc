// The wall measures (coupling/analysis/wall_measures.h) against hand-worked values.
//
// Wall convergence of an imposed displacement field: points on the wall r = a at the
// directions (j + 1/2) degrees, displaced by u_r = A + B cos 2 theta, u_theta = C sin 2 theta.
// Within 10 degrees of theta = 90 degrees and of 270 degrees lie the 2 x 20 points with
// 2 theta = 180 degrees + (2m + 1) degrees, m = -10..9, so the mean u_r is
// A - B (1/10) sum_{m=0}^{9} cos((2m + 1) deg) = A - B sin(20 deg) / (20 sin(1 deg))
// (sum_{m<n} cos((2m + 1) x) = sin(2 n x) / (2 sin x)); u_theta does not enter. Tolerance
// 1e-12 relative: 40 roundings of O(1) terms.
//
// The sector ring's reference average (WallStress::contact_points): the midpoint rule over
// 20 radii with the area weight r and 11 equally spaced angles from -10 to +10 degrees. For a
// reference r cos(theta' - theta) it separates: the radial part is sum r_i^2 / sum r_i, exact
// for sum r_i (linear) and, for r^2, the midpoint rule's error (r1 - r0) h^2 / 12 below the
// integral (h the radial step); the angular part is the Dirichlet sum
// sin(11 d / 2) / (11 sin(d / 2)), d = 2 degrees. Tolerance 1e-12 relative.
//
// The balls' measure of sigma_theta (WallStress::balls) in an affinely strained bonded
// hexagonal lattice: each inner ball carries the same stress, and (1 - n) times it is the
// lattice's stress C : eps (REFERENCE.md 3.3), so sigma_theta at the sector's axis is
// -e_theta . (C : eps) e_theta. Tolerance 2 |eps| relative: the closed form is linear in the
// strain; the forces and contact points of the strained lattice differ from it at O(|eps|).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <map>
#include <vector>

#include "coupling/analysis/wall_measures.h"
#include "lattice.h"

using namespace cairn;
using namespace cairn::coupling;
using dem::Vec2;

namespace
{
  bool
  root()
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank == 0;
  }

  constexpr double a = 13, A = -2e-3, B = 1e-3, C = 4e-4, deg = M_PI / 180;

  Vec2
  imposed(const Vec2 &X)
  {
    const double t = std::atan2(X.y(), X.x());
    const Vec2   er(std::cos(t), std::sin(t)), et(-std::sin(t), std::cos(t));
    return (A + B * std::cos(2 * t)) * er + C * std::sin(2 * t) * et;
  }

  double
  expected_crown()
  {
    return A - B * std::sin(20 * deg) / (20 * std::sin(1 * deg));
  }
} // namespace

TEST(WallMeasures, MeanRadialDisplacementOfAnImposedField)
{
  std::vector<Vec2> X, u;
  if (root()) // the points on rank 0 only; the mean on every rank
    for (int j = 0; j < 360; ++j)
      {
        const double t = (j + 0.5) * deg;
        X.emplace_back(a * std::cos(t), a * std::sin(t));
        u.push_back(imposed(X.back()));
      }
  const double crown = mean_radial_displacement(X, u, M_PI / 2, MPI_COMM_WORLD);
  EXPECT_NEAR(crown, expected_crown(), 1e-12 * std::abs(A));
  // At theta = 0 the cosine is +: A + B sin(20 deg) / (20 sin(1 deg)).
  const double side = mean_radial_displacement(X, u, 0, MPI_COMM_WORLD);
  EXPECT_NEAR(side, A + B * std::sin(20 * deg) / (20 * std::sin(1 * deg)), 1e-12 * std::abs(A));
}

TEST(WallMeasures, WallConvergenceReadsOnlyTheWallBalls)
{
  // The gathered balls at X + u(X), the wall's positions by id; balls off the wall list
  // (id >= 1000, displaced far) must not count.
  std::vector<dem::Balls::Record> all;
  std::map<dem::BallId, Vec2>     wall;
  if (root())
    for (int j = 0; j < 360; ++j)
      {
        const double t = (j + 0.5) * deg;
        const Vec2   X(a * std::cos(t), a * std::sin(t));
        wall[j] = X;
        all.push_back(dem::Simulation::make_ball(j, X + imposed(X), 0.2, 2700));
        all.push_back(dem::Simulation::make_ball(1000 + j, 1.1 * X, 0.2, 2700));
      }
  const double uc = wall_convergence(all, wall, M_PI / 2, MPI_COMM_WORLD);
  EXPECT_NEAR(uc, expected_crown(), 1e-12 * std::abs(A));
}

TEST(WallMeasures, SectorRingAverageOfAReferenceField)
{
  const test::Lattice                   lattice(2.0, false);
  const std::vector<dem::Balls::Record> none;
  const double                          theta = 0.3, r0 = 13.4, r1 = 14.2;
  const WallStress                      ws{*lattice.sim,
                      [&](double r, double t) { return r * std::cos(t - theta); },
                      none,
                      0.1,
                      MPI_COMM_WORLD};
  const double                          h = (r1 - r0) / 20, d = 2 * deg;
  const double                          radial =
    ((r1 * r1 * r1 - r0 * r0 * r0) / 3 - (r1 - r0) * h * h / 12) / ((r1 * r1 - r0 * r0) / 2);
  const double angular = std::sin(11 * d / 2) / (11 * std::sin(d / 2));
  EXPECT_NEAR(ws.contact_points(theta, r0, r1).second, radial * angular, 1e-12 * r1);
}

TEST(WallMeasures, BallsMeasureOfAStrainedLatticeIsItsStress)
{
  test::Lattice lattice(3.0, true);
  Mat2          eps;
  eps << -2e-4, 0.5e-4, 0.5e-4, -1e-4;
  lattice.sim->displace([&](const dem::Balls::Record &b) -> Vec2 { return eps * b.x; });
  lattice.sim->refresh_forces();
  const Mat2       sigma = test::Lattice::lame(true).stress(eps);
  const auto       all   = lattice.sim->gather_balls();
  const WallStress ws{*lattice.sim,
                      [](double, double) { return 5e6; },
                      all,
                      1 - test::Lattice::solid_fraction(),
                      MPI_COMM_WORLD};
  for (const double theta : {M_PI / 2, 0.0, 0.7})
    {
      // A sector ring inside the lattice (r < 3 m), away from its outer balls.
      const auto   st       = ws.balls(theta, 1.0, 2.2);
      const double expected = polar_stress(sigma, theta)[1];
      EXPECT_NEAR(st.first, expected, 2 * eps.norm() * sigma.norm()) << "theta " << theta;
      EXPECT_NEAR(st.second, 5e6, 1e-12 * 5e6); // a uniform reference averages to itself
    }
}

TEST(WallMeasures, FailureDepthsOnEveryRank)
{
  // No cracks: both notches at the wall, on every rank.
  const auto d = failure_depths({}, {13, 20, M_PI / 2, 15 * deg, 0.4, 0.1, 1.0}, MPI_COMM_WORLD);
  EXPECT_EQ(d[0], 13);
  EXPECT_EQ(d[1], 13);
}
