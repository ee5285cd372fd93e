// The blow-up guards (each triggered here) and checkpoint/resume of the engine with
// every contact law, servo walls and the energy accumulators. Reference for resume: the same
// run uninterrupted; tolerance 0 (bitwise), on 1 and 2 ranks (unit_tests_2ranks).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "dem/random.h"
#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn;
using namespace cairn::dem;
using namespace cairn::dem::test;

namespace
{
  LinearLaw
  linear(double k)
  {
    return linear_law(k, k, 0.5);
  }

  /// The message of the GuardError that `f` throws ("" if none).
  template <typename F>
  std::string
  guard_message(F f)
  {
    try
      {
        f();
      }
    catch (const GuardError &e)
      {
        return e.what();
      }
    return "";
  }

  /// A dense random gas in a walled box: a servo lid, gravity, energy tracking.
  void
  build_gas(Simulation &sim)
  {
    Random rng(7);
    BallId id = 0;
    for (int iy = 0; iy < 14; ++iy)
      for (int ix = 0; ix < 14; ++ix)
        {
          auto b  = Simulation::make_ball(id++,
                                         Vec2(-0.65 + 0.1 * ix, -0.65 + 0.1 * iy),
                                         rng.uniform(0.03, 0.049),
                                         2000);
          b.v     = Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1));
          b.omega = rng.uniform(-5, 5);
          sim.add_ball(b);
        }
    SquareWalls walls      = square_walls(0.75);
    walls.lid.servo        = true;
    walls.lid.target_force = 2e4;
    walls.lid.max_speed    = 0.5;
    add_walls(sim, walls);
  }

  SimulationParameters
  gas_parameters()
  {
    SimulationParameters p;
    p.gravity        = Vec2(0, -9.81);
    p.local_damping  = 0.1;
    p.viscous_normal = 0.05;
    p.track_energy   = true;
    p.max_radius     = 0.05;
    return p;
  }

  void
  expect_same(const Simulation &a, const Simulation &b)
  {
    const auto ra = a.gather_balls(), rb = b.gather_balls();
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t k = 0; k < ra.size(); ++k)
      {
        EXPECT_EQ(ra[k].id, rb[k].id);
        EXPECT_EQ(std::memcmp(ra[k].x.data(), rb[k].x.data(), sizeof(double) * 2), 0);
        EXPECT_EQ(std::memcmp(ra[k].v.data(), rb[k].v.data(), sizeof(double) * 2), 0);
        EXPECT_EQ(std::memcmp(&ra[k].omega, &rb[k].omega, sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(&ra[k].theta, &rb[k].theta, sizeof(double)), 0);
      }
    EXPECT_EQ(a.step(), b.step());
    EXPECT_EQ(
      std::memcmp(&a.diagnostics().damping_work, &b.diagnostics().damping_work, sizeof(double)), 0);
    EXPECT_EQ(a.diagnostics().kinetic_energy, b.diagnostics().kinetic_energy);
    EXPECT_EQ(a.diagnostics().strain_energy, b.diagnostics().strain_energy);
    EXPECT_EQ(a.rebuilds(), b.rebuilds());
    auto &wa = const_cast<Simulation &>(a).walls(), &wb = const_cast<Simulation &>(b).walls();
    for (std::size_t w = 0; w < wa.size(); ++w)
      EXPECT_EQ(std::memcmp(wa[w].p0.data(), wb[w].p0.data(), sizeof(double) * 2), 0);
  }

  /// Runs 3000 steps uninterrupted and 1300 + checkpoint + (a new engine) 1700, compares.
  void
  check_resume(const ContactModel &law)
  {
    const auto p = gas_parameters();
    Simulation whole(MPI_COMM_WORLD, box(1), p, law, law);
    build_gas(whole);
    whole.setup();
    Simulation first(MPI_COMM_WORLD, box(1), p, law, law);
    build_gas(first);
    first.setup();
    first.cycle(1300);
    std::stringstream file;
    first.write_checkpoint(file);
    // The second half in a new engine: only the walls (their number is checked) are added.
    Simulation second(MPI_COMM_WORLD, box(1), p, law, law);
    for (const auto &w : first.walls())
      second.add_wall(w);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    std::stringstream in(rank == 0 ? file.str() : std::string());
    second.read_checkpoint(in);
    EXPECT_EQ(second.step(), 1300u);
    whole.cycle(1300);
    whole.cycle(1700);
    second.cycle(1700);
    EXPECT_GT(whole.rebuilds(), 3u); // the Verlet list was rebuilt after the cut, too
    expect_same(whole, second);
    first.cycle(1700); // writing the checkpoint did not change the run
    expect_same(whole, first);
  }
} // namespace

TEST(Guards, NonFiniteForceStopsTheRun)
{
  SimulationParameters p;
  p.time_step = 1e-4;
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear(1e6), linear(1e6));
  sim.add_ball(Simulation::make_ball(7, Vec2(0, 0), 0.1, 1000));
  sim.setup();
  sim.cycle(3);
  sim.set_external_force(7, Vec2(std::numeric_limits<double>::quiet_NaN(), 0));
  const std::string m = guard_message([&] { sim.cycle(1); });
  // The rank that owns the ball names it; the others learn that the run stopped.
  EXPECT_NE(m.find("step 3"), std::string::npos) << m;
  if (m.find("another rank") == std::string::npos)
    {
      EXPECT_NE(m.find("the force on ball 7 is not finite"), std::string::npos) << m;
    }
}

TEST(Guards, LargeMoveStopsTheRun)
{
  // v dt = 100 x 1e-4 = 0.01 m > 0.5 x R = 0.005 m.
  SimulationParameters p;
  p.time_step = 1e-4;
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear(1e6), linear(1e6));
  auto       b = Simulation::make_ball(3, Vec2(0, 0), 0.01, 1000);
  b.v          = Vec2(100, 0);
  sim.add_ball(b);
  sim.setup();
  const std::string m = guard_message([&] { sim.cycle(1); });
  EXPECT_NE(m.find("step 0"), std::string::npos) << m;
  if (m.find("another rank") == std::string::npos)
    {
      EXPECT_NE(m.find("ball 3 moved 0.01 m in one step"), std::string::npos) << m;
    }
}

TEST(Guards, OverlapBeyondHalfTheRadiusStopsTheRun)
{
  // Two balls overlapping by 0.06 m, 0.6 of the smaller radius 0.1: stopped at step 0, both
  // ids named (on the rank that sees the pair).
  SimulationParameters p;
  p.impact_fraction = 0; // the overlap guard alone (the impact guard sees the push-off)
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear(1e6), linear(1e6));
  sim.add_ball(Simulation::make_ball(11, Vec2(0, 0), 0.1, 1000));
  sim.add_ball(Simulation::make_ball(12, Vec2(0.2, 0), 0.16, 1000));
  sim.setup();
  const std::string m = guard_message([&] { sim.cycle(1); });
  EXPECT_NE(m.find("step 0"), std::string::npos) << m;
  if (m.find("another rank") == std::string::npos)
    {
      EXPECT_NE(m.find("balls 11 and 12 overlap by 0.06"), std::string::npos) << m;
      EXPECT_NE(m.find("time step is too large"), std::string::npos) << m;
    }
}

TEST(Guards, OverlapWithAWallStopsTheRun)
{
  SimulationParameters p;
  p.impact_fraction = 0; // the overlap guard alone (the impact guard sees the push-off)
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear(1e6), linear(1e6));
  sim.add_ball(Simulation::make_ball(5, Vec2(0, 0.04), 0.1, 1000));
  Wall floor;
  floor.p0 = Vec2(-1, 0), floor.p1 = Vec2(1, 0);
  sim.add_wall(floor);
  sim.setup();
  const std::string m = guard_message([&] { sim.cycle(1); });
  if (m.find("another rank") == std::string::npos)
    {
      EXPECT_NE(m.find("ball 5 overlaps wall 0"), std::string::npos) << m;
    }
  else
    {
      EXPECT_NE(m.find("step 0"), std::string::npos) << m;
    }
}

TEST(Guards, ModerateOverlapRuns)
{
  // 0.4 of the radius is below the guard: no error.
  SimulationParameters p;
  p.impact_fraction = 0; // the overlap guard alone (the impact guard sees the push-off)
  Simulation sim(MPI_COMM_WORLD, box(10), p, linear(1e6), linear(1e6));
  sim.add_ball(Simulation::make_ball(11, Vec2(0, 0), 0.1, 1000));
  sim.add_ball(Simulation::make_ball(12, Vec2(0.16, 0), 0.1, 1000));
  sim.setup();
  EXPECT_EQ(guard_message([&] { sim.cycle(1); }), "");
}

TEST(Checkpoint, ResumeIsBitwiseIdenticalLinear)
{
  check_resume(linear(2e6));
}

TEST(Checkpoint, ResumeIsBitwiseIdenticalKelvin)
{
  check_resume(
    KelvinLaw({2e6, 2e6, 2e3}, {2e6, 2e6, 2e3}, 0.5, ViscoelasticIntegrator::exponential));
}

TEST(Checkpoint, ResumeIsBitwiseIdenticalBurgers)
{
  check_resume(BurgersLaw(
    {2e6, 2e6, 2e3, 1e9}, {2e6, 2e6, 2e3, 1e9}, 0.5, ViscoelasticIntegrator::trapezoidal));
}

TEST(Checkpoint, RefusesAnotherContactLaw)
{
  const auto p = gas_parameters();
  Simulation a(MPI_COMM_WORLD, box(1), p, linear(2e6), linear(2e6));
  build_gas(a);
  a.setup();
  std::stringstream file;
  a.write_checkpoint(file);
  const ContactModel k =
    KelvinLaw({2e6, 2e6, 2e3}, {2e6, 2e6, 2e3}, 0.5, ViscoelasticIntegrator::exponential);
  Simulation b(MPI_COMM_WORLD, box(1), p, k, k);
  for (const auto &w : a.walls())
    b.add_wall(w);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::stringstream in(rank == 0 ? file.str() : std::string());
  EXPECT_THROW(b.read_checkpoint(in), InputError);
}
