// The excavation's supports (coupling/excavation.h) in an affinely strained bonded hexagonal
// lattice, a uniform stress sigma = C : eps (REFERENCE.md 3.3) in which every inner ball is
// in equilibrium:
// - after the balls inside r = a are removed and their forces applied as supports, every
//   remaining inner ball is still in equilibrium (the supports are what the removed balls
//   gave): |f + f_ext| below 1e-9 of the largest support force (rounding of sums of six forces
//   of that size);
// - the supports on the upper half of the wall add up to the force the lower half of the disc
//   gave the upper one across the diameter (the removed upper half is in equilibrium): the
//   springs of the pairs that cross the diameter with a ball in the opening, each
//   -L (k_n n n^T + k_s t t^T) eps n on its upper ball (REFERENCE.md 3.3's lattice, contact
//   and bond in parallel); tolerance 2 |eps| relative, the springs' linearization in the
//   strain. That is the continuum's traction -sigma . (0, 2a) (Cauchy, the rock's outward
//   normal -e_r integrated over the half circle) to within the chord's two ends, a pair at
//   each (checked to 10 %, about two pair forces against 2 (2a / L)).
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
  Mat2
  strain()
  {
    Mat2 e;
    e << -2e-4, 0.5e-4, 0.5e-4, -1e-4;
    return e;
  }

  constexpr double a = 1.5;
} // namespace

TEST(Excavation, SupportsKeepTheRemainingBallsInEquilibrium)
{
  test::Lattice    lattice(4.0, true);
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
  test::Lattice    lattice(4.0, true);
  dem::Simulation &sim = *lattice.sim;
  sim.displace([&](const dem::Balls::Record &b) -> Vec2 { return strain() * b.x; });
  sim.refresh_forces();
  const Opening o     = excavate(sim, a, 3 * test::Lattice::R, 4 * test::Lattice::R);
  Vec2          upper = Vec2::Zero();
  for (std::size_t k = 0; k < o.supports.ids.size(); ++k) // every rank holds them all
    if (o.supports.x[k].y() > 0)
      upper += o.supports.force[k];
  // The closed form: the pairs (u above the diameter, l below) with a ball in the opening,
  // each pushing u by -L (k_n n n^T + k_s t t^T) eps n (n the unit vector from l to u).
  const auto   sec      = test::Lattice::bond().section(test::Lattice::R, test::Lattice::R);
  const double kn       = test::Lattice::kn + sec.kn * sec.area,
               ks       = test::Lattice::ks + sec.ks * sec.area;
  const double L        = 2 * test::Lattice::R;
  const Mat2   e        = strain();
  Vec2         expected = Vec2::Zero();
  long         pairs    = 0;
  for (const Vec2 &Xu : lattice.X)
    for (const Vec2 &Xl : lattice.X)
      {
        const Vec2 xu = Xu + e * Xu, xl = Xl + e * Xl;
        if (!(xu.y() > 0 && xl.y() < 0 && (Xu - Xl).norm() < 1.01 * L))
          continue;
        if (!(xu.norm() < a || xl.norm() < a))
          continue;
        const Vec2 n = (Xu - Xl) / L, t(-n.y(), n.x());
        expected += -L * (kn * n * n.transpose() + ks * t * t.transpose()) * (e * n);
        ++pairs;
      }
  ASSERT_GT(pairs, 20); // about 2 (2a / L) diagonal pairs cross the diameter
  EXPECT_NEAR(upper.x(), expected.x(), 2 * e.norm() * expected.norm());
  EXPECT_NEAR(upper.y(), expected.y(), 2 * e.norm() * expected.norm());
  // The continuum's -sigma (0, 2a) is the same to within the chord's two ends (a pair each).
  const Vec2 continuum = -test::Lattice::lame(true).stress(e) * Vec2(0, 2 * a);
  EXPECT_LT((expected - continuum).norm(), 0.1 * continuum.norm());
}

TEST(Excavation, ReleaseScheduleEndsWithoutSupports)
{
  EXPECT_EQ(relaxation(0, 5), 0.0);
  EXPECT_EQ(relaxation(2, 5), 0.4);
  EXPECT_EQ(1 - relaxation(5, 5), 0.0);
}
