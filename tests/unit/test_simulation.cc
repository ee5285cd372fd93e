// Engine-level checks with analytic references: free flight under gravity, the critical step,
// the errors a user can cause.
#include <gtest/gtest.h>
#include <mpi.h>

#include <map>
#include <set>

#include "dem/error.h"
#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn;
using namespace cairn::dem;
using namespace cairn::dem::test;

TEST(Simulation, FreeFlightIsExactUnderGravity)
{
  // Central differences integrate constant acceleration exactly at the half steps:
  // v^{n+1/2} = v0 + g (n+1) dt, x^{n} = x0 + sum v dt. Reference: the closed-form sums.
  SimulationParameters p;
  p.gravity       = Vec2(0, -9.81);
  p.local_damping = 0;
  p.time_step     = 1e-4;
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear_law(1e6, 1e6, 0.5), linear_law(1e6, 1e6, 0.5));
  auto       b = Simulation::make_ball(0, Vec2(0, 5), 0.1, 1000);
  b.v          = Vec2(1, 0);
  sim.add_ball(b);
  sim.setup();
  const int n = 1000;
  sim.cycle(n);
  const auto all = sim.gather_balls();
  int        rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    {
      ASSERT_EQ(all.size(), 1u);
      const double dt = 1e-4;
      // x^n = x0 + v0 n dt + g dt^2 n(n+1)/2
      EXPECT_NEAR(all[0].x.y(), 5 - 9.81 * dt * dt * n * (n + 1) / 2, 1e-12);
      EXPECT_NEAR(all[0].x.x(), 1.0 * n * dt, 1e-12);
      EXPECT_NEAR(all[0].v.y(), -9.81 * n * dt, 1e-12);
    }
}

TEST(Simulation, CriticalStepIsPfcEstimate)
{
  // Two touching equal balls: each has one contact, k = k_n + k_s; sqrt(m/k) against
  // sqrt(I / (k_s R^2)) = sqrt(m/(2 k_s)): the smaller one.
  SimulationParameters p;
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear_law(4e6, 1e6, 0.5), linear_law(4e6, 1e6, 0.5));
  sim.add_ball(Simulation::make_ball(0, Vec2(0, 0), 0.1, 1000));
  sim.add_ball(Simulation::make_ball(1, Vec2(0.199, 0), 0.1, 1000));
  sim.setup();
  const double m = 1000 * M_PI * 0.01;
  EXPECT_NEAR(sim.critical_time_step(), std::min(std::sqrt(m / 5e6), std::sqrt(m / 2e6)), 1e-15);
  EXPECT_NEAR(sim.time_step(), 0.8 * sim.critical_time_step(), 1e-15);
}

TEST(Simulation, RefusesWhatAUserGetsWrong)
{
  SimulationParameters p;
  {
    Simulation sim(MPI_COMM_WORLD, box(1), p, linear_law(1e6, 1e6, 0.5), linear_law(1e6, 1e6, 0.5));
    EXPECT_THROW(sim.setup(), InputError); // no balls
  }
  {
    Simulation sim(MPI_COMM_WORLD, box(1), p, linear_law(1e6, 1e6, 0.5), linear_law(1e6, 1e6, 0.5));
    sim.add_ball(Simulation::make_ball(0, Vec2(5, 0), 0.1, 1000));
    EXPECT_THROW(sim.setup(), InputError); // outside the domain
  }
  {
    SimulationParameters q;
    q.time_step = 1.0;
    Simulation sim(MPI_COMM_WORLD, box(1), q, linear_law(1e6, 1e6, 0.5), linear_law(1e6, 1e6, 0.5));
    sim.add_ball(Simulation::make_ball(0, Vec2(0, 0), 0.1, 1000));
    EXPECT_THROW(sim.setup(), InputError); // step above the critical one
  }
  SimulationParameters bad;
  bad.local_damping = 1.2;
  EXPECT_THROW(Simulation(MPI_COMM_WORLD, box(1), bad, linear_law(1, 1, 0), linear_law(1, 1, 0)),
               InputError);
}

TEST(Simulation, RemovalKeepingHistoryRemovesExactlyThePredicatesBalls)
{
  // A compressed square packing (spacing 0.19 m, radius 0.1 m) expanding: the balls move,
  // rebuild and migrate between the slabs while they run. remove_balls(keep_history) rebuilds
  // before it flags, so the balls removed are exactly those the predicate selects, on any
  // number of ranks. Reference: the predicate applied to the gathered positions before the
  // removal. (Flagging before that rebuild removed the wrong balls on 2 ranks in the tunnel's
  // excavation, 234 of 3401 kept; this scene does not reproduce that order of slots, the
  // tunnel scene checks its removal itself.)
  SimulationParameters p;
  p.time_step = 1e-4;
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear_law(1e6, 1e6, 0.5), linear_law(1e6, 1e6, 0.5));
  BallId     id = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      sim.add_ball(Simulation::make_ball(id++, Vec2(-3.7 + 0.19 * i, -3.7 + 0.19 * j), 0.1, 1000));
  sim.setup();
  for (int s = 0; s < 37; ++s)
    sim.cycle(1);
  auto gone = [](const Balls::Record &b, int) { return (b.x - Vec2(0.3, 0.1)).norm() < 1.5; };
  std::set<BallId> expected;
  for (const auto &b : sim.gather_balls())
    if (!gone(b, 0))
      expected.insert(b.id);
  const long       removed = sim.remove_balls(gone, true);
  std::set<BallId> kept;
  for (const auto &b : sim.gather_balls())
    kept.insert(b.id);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    {
      EXPECT_EQ(kept, expected);
      EXPECT_EQ(removed, 1600 - static_cast<long>(expected.size()));
    }
}

TEST(Simulation, DisplaceAndRefreshKeepEachBallsVelocityAcrossAMigration)
{
  // Free balls (1 m apart, radius 0.1 m: no contacts, no gravity, no damping), each with its
  // own velocity. displace(d) by more than the skin moves half of them across the slab
  // boundary of 2 ranks, so the force evaluation inside rebuilds, migrates and renumbers the
  // balls; refresh_forces() after request_rebuild() does the same without motion. Reference:
  // free flight, x = x0 + d + v dt after displace, x unchanged after refresh, v and omega those
  // given to the ball (before the fix, the kept velocities went back by slot and landed on
  // other balls after the rebuild: a tunnel resumed on 2 ranks diverged).
  SimulationParameters p;
  p.time_step     = 1e-3;
  p.local_damping = 0;
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear_law(1e6, 1e6, 0.5), linear_law(1e6, 1e6, 0.5));
  auto       vel  = [](BallId id) { return Vec2(0.01 * double(id), -0.02 * double(id % 7)); };
  auto       spin = [](BallId id) { return 0.1 * double(id % 5) - 0.2; };
  BallId     id   = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j, ++id)
      {
        auto b  = Simulation::make_ball(id, Vec2(-8 + i, -6 + j), 0.1, 1000);
        b.v     = vel(id);
        b.omega = spin(id);
        sim.add_ball(b);
      }
  sim.setup();
  sim.cycle(3);
  std::map<BallId, Vec2> x0;
  for (const auto &b : sim.gather_balls())
    x0[b.id] = b.x;
  const Vec2 d(3.0, 0.5);
  sim.displace([&](const Balls::Record &) { return d; });
  sim.request_rebuild();
  sim.refresh_forces();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const auto all = sim.gather_balls();
  if (rank == 0)
    {
      ASSERT_EQ(all.size(), 144u);
      for (const auto &b : all)
        {
          // Tolerance: a few ulps of the 10 m coordinates.
          const Vec2 expect = x0.at(b.id) + d + vel(b.id) * 1e-3;
          EXPECT_NEAR(b.x.x(), expect.x(), 1e-13) << "ball " << b.id;
          EXPECT_NEAR(b.x.y(), expect.y(), 1e-13) << "ball " << b.id;
          EXPECT_EQ(b.v, vel(b.id)) << "ball " << b.id;
          EXPECT_EQ(b.omega, spin(b.id)) << "ball " << b.id;
        }
    }
}

TEST(Simulation, BallStressOfAUniformlyCompressedLatticeDoesNotAliasWithTheRegion)
{
  // A hexagonal lattice of equal discs (R = 0.1 m) at spacing L = 2R (1 - 1e-3): every contact
  // overlaps by 2R - L, F_n = k_n (2R - L). Reference (closed form): the lattice's stress is
  // isotropic, sigma = -sqrt(3) F_n / L (3 contacts per cell of area sqrt(3)/2 L^2), and its
  // solid fraction is pi R^2 / (sqrt(3)/2 L^2). PFC's measurement region of whole balls,
  // (1 - n) moment / volume, must give it for any strip of rows, whichever way the strip's
  // edges cut between the rows (7 offsets over one row spacing, width 2.3 row spacings, the
  // case where a contact-point average holds two rows or three against the same area). On 2
  // ranks the strip's balls and pairs straddle the subdomain boundary. Tolerance 1e-9: the
  // sums' fixed-point quantum is 2^-40 of the largest term, the forces are exact.
  const double         R = 0.1, L = 2 * R * (1 - 1e-3), kn = 1e9, h = L * std::sqrt(3.0) / 2;
  SimulationParameters p;
  p.local_damping = 0;
  p.time_step     = 1e-6;
  Simulation sim(
    MPI_COMM_WORLD, box(3), p, linear_law(kn, 0.5 * kn, 0.5), linear_law(kn, 0.5 * kn, 0.5));
  BallId id = 0;
  for (int k = -10; k <= 10; ++k)
    for (int i = -10; i <= 10; ++i)
      sim.add_ball(Simulation::make_ball(id++, Vec2((i + 0.5 * (k & 1)) * L, k * h), R, 2700));
  sim.setup();
  sim.refresh_forces();
  const double fn = kn * (2 * R - L), sigma = -std::sqrt(3.0) * fn / L;
  const double solid = M_PI * R * R / (std::sqrt(3.0) / 2 * L * L);
  for (int o = 0; o < 7; ++o)
    {
      const double y0 = -1.15 * h + o * h / 7, y1 = y0 + 2.3 * h;
      const auto   bs = sim.ball_stress(
        [&](const Vec2 &x) { return x.y() >= y0 && x.y() < y1 && std::abs(x.x()) < 5 * L; });
      ASSERT_GT(bs.volume, 0);
      const Eigen::Matrix2d s = solid * bs.moment / bs.volume;
      EXPECT_NEAR(s(0, 0) / sigma, 1, 1e-9) << "offset " << o;
      EXPECT_NEAR(s(1, 1) / sigma, 1, 1e-9) << "offset " << o;
      EXPECT_NEAR(s(0, 1) / sigma, 0, 1e-9) << "offset " << o;
    }
}
