// The excavation's supports (coupling/excavation.h) in an affinely strained bonded hexagonal
// lattice, a uniform stress sigma = C : eps (REFERENCE.md 3.3) in which every inner ball is
// in equilibrium:
// - after the balls inside r = a are removed and their forces applied as supports, every
//   remaining inner ball is still in equilibrium (the supports are what the removed balls
//   gave): |f + f_ext| below 1e-9 of the largest support force (rounding of sums of six forces
//   of that size);
// - the supports on the upper half of the wall add up to the traction the removed disc gave
//   the rock there, -sigma . (0, 2a) (Cauchy, the rock's outward normal -e_r integrated over
//   the half circle: int -e_r ds = -(0, 2a)), the closed form. The lattice's rows are parallel
//   to the diameter and cut between, so the force across it per unit length is exactly
//   sigma e_y; only the two ends of the chord, where a pair may fall on either side, differ:
//   tolerance 4 times the largest support force (two pairs at each end).
// - the release schedule leaves 1 - k/n of the supports after stage k: none after the last.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>

#include "coupling/excavation.h"
#include "lattice.h"

using namespace cairn;
using namespace cairn::coupling;
using dem::Vec2;

namespace
{
  Mat2 strain()
  {
    Mat2 e;
    e << -2e-4, 0.5e-4, 0.5e-4, -1e-4;
    return e;
  }

  constexpr double a = 1.5;
} // namespace

TEST(Excavation, SupportsKeepTheRemainingBallsInEquilibrium)
{
  test::Lattice lattice(4.0, true);
  dem::Simulation &sim = *lattice.sim;
  sim.displace([&](const dem::Balls::Record &b) -> Vec2 { return strain() * b.x; });
  sim.refresh_forces();
  const Opening o = excavate(sim, a, 3 * test::Lattice::R, 4 * test::Lattice::R);
  ASSERT_GT(o.removed, 0);
  ASSERT_EQ(o.supports.ids.size(), o.supports.force.size());
  double fmax = 0;
  for (const Vec2 &f : o.supports.force)
    fmax = std::max(fmax, f.norm());
  ASSERT_GT(fmax, 0);
  sim.refresh_forces();
  const auto &b     = sim.balls();
  double      worst = 0;
  for (std::size_t i = 0; i < b.n_owned; ++i)
    {
      EXPECT_GE(b.x[i].norm(), a);
      if (b.x[i].norm() < 3.0) // inner balls (the lattice's own edge at 4 m is not balanced)
        worst = std::max(worst, (b.f[i] + b.f_ext[i]).norm());
    }
  double all_worst = 0;
  MPI_Allreduce(&worst, &all_worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_LT(all_worst, 1e-9 * fmax);
}

TEST(Excavation, SupportsOfTheUpperWallAgainstTheClosedForm)
{
  test::Lattice lattice(4.0, true);
  dem::Simulation &sim = *lattice.sim;
  sim.displace([&](const dem::Balls::Record &b) -> Vec2 { return strain() * b.x; });
  sim.refresh_forces();
  const Opening o = excavate(sim, a, 3 * test::Lattice::R, 4 * test::Lattice::R);
  Vec2          upper = Vec2::Zero();
  double        fmax  = 0;
  for (std::size_t k = 0; k < o.supports.ids.size(); ++k) // every rank holds them all
    {
      if (o.supports.x[k].y() > 0)
        upper += o.supports.force[k];
      fmax = std::max(fmax, o.supports.force[k].norm());
    }
  const Mat2 sigma    = test::Lattice::lame(true).stress(strain());
  const Vec2 expected = -sigma * Vec2(0, 2 * a);
  EXPECT_NEAR(upper.x(), expected.x(), 4 * fmax);
  EXPECT_NEAR(upper.y(), expected.y(), 4 * fmax);
  // The closed form is not within the tolerance of zero: the test can tell.
  EXPECT_GT(expected.norm(), 10 * 4 * fmax);
}

TEST(Excavation, ReleaseScheduleEndsWithoutSupports)
{
  EXPECT_EQ(relaxation(0, 5), 0.0);
  EXPECT_EQ(relaxation(2, 5), 0.4);
  EXPECT_EQ(1 - relaxation(5, 5), 0.0);
}
