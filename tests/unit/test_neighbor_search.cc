// Cell binning against the O(N^2) reference: no missed and no spurious pairs, for a
// polydisperse packing with a radius ratio of 10 and for periodic images.
#include <gtest/gtest.h>
#include <mpi.h>

#include "cases/scenes/common.h"
#include "dem/decomposition.h"
#include "dem/neighbor_search.h"

using namespace cairn;
using namespace cairn::dem;

namespace
{
  Balls
  random_balls(std::size_t n, double rmin, double rmax, double L, std::uint64_t seed)
  {
    Random rng(seed);
    Balls  b;
    for (std::size_t i = 0; i < n; ++i)
      {
        Balls::Record r;
        r.id     = static_cast<BallId>((i * 7919) % 100003);
        r.x      = Vec2(rng.uniform(0, L), rng.uniform(0, L));
        r.radius = rng.uniform(rmin, rmax);
        r.mass = r.inertia = 1;
        b.push_back(r);
      }
    b.n_owned = b.size();
    return b;
  }

  bool
  same_pairs(const std::vector<CandidatePair> &a, const std::vector<CandidatePair> &b)
  {
    if (a.size() != b.size())
      return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!(a[k].key == b[k].key))
        return false;
    return true;
  }
} // namespace

TEST(NeighborSearch, MatchesBruteForceWithRadiusRatio10)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Balls                      b    = random_balls(1500, 0.01, 0.1, 4.0, 11);
  const double               skin = 0.01;
  std::vector<CandidatePair> fast, slow;
  find_pairs(b, skin, 2 * 0.1 + skin, fast);
  find_pairs_brute_force(b, skin, slow);
  EXPECT_GT(slow.size(), 500u); // the test is not vacuous
  EXPECT_TRUE(same_pairs(fast, slow));
}

TEST(NeighborSearch, PeriodicImagesFindPairsAcrossTheSeam)
{
  // One rank's decomposition of a periodic box makes the images; every pair of the brute-force
  // minimum-image search must appear (as a direct pair or through an image).
  Domain d;
  d.hi       = Vec2(3.0, 2.0);
  d.periodic = {{true, true}};
  Balls b    = random_balls(400, 0.02, 0.08, 2.0, 5);
  for (auto &x : b.x)
    x.x() *= 1.5;
  const double  skin = 0.01, reach = 2 * 0.08 + skin;
  MPI_Comm      self = MPI_COMM_SELF;
  Decomposition dec(self, d, reach);
  dec.build_ghosts(b);
  std::vector<CandidatePair> pairs;
  find_pairs(b, skin, reach, pairs);
  // Reference: all minimum-image pairs among the owned balls.
  std::vector<PairKey> ref, got;
  for (std::size_t i = 0; i < b.n_owned; ++i)
    for (std::size_t j = i + 1; j < b.n_owned; ++j)
      {
        Vec2 dd = b.x[j] - b.x[i];
        for (int k = 0; k < 2; ++k)
          dd[k] -= d.length(k) * std::round(dd[k] / d.length(k));
        const double r = b.radius[i] + b.radius[j] + skin;
        if (dd.squaredNorm() < r * r)
          ref.push_back(make_key(b.id[i], b.id[j]));
      }
  for (const auto &p : pairs)
    got.push_back(p.key);
  std::sort(ref.begin(), ref.end());
  got.erase(std::unique(got.begin(), got.end()), got.end());
  ASSERT_GT(ref.size(), 50u);
  ASSERT_EQ(ref.size(), got.size());
  for (std::size_t k = 0; k < ref.size(); ++k)
    EXPECT_TRUE(ref[k] == got[k]);
}

// A ball far away from the others (1e12 m against radii of 1 mm) must not make the
// cell grid allocate (extent / cell size)^2 cells: the grid is capped at 4 cells per ball.
// The pairs are still exactly the brute-force ones.
TEST(NeighborSearch, FarAwayBallDoesNotBlowUpTheGrid)
{
  Balls         b = random_balls(200, 1e-3, 2e-3, 0.05, 5);
  Balls::Record far;
  far.id     = 999999;
  far.x      = Vec2(1e12, -1e12);
  far.radius = 1e-3;
  far.mass = far.inertia = 1;
  b.push_back(far);
  b.n_owned                       = b.size();
  const double               skin = 2e-4;
  std::vector<CandidatePair> fast, slow;
  find_pairs(b, skin, 2 * 2e-3 + skin, fast); // uncapped: 2.5e14 x 2.5e14 cells
  find_pairs_brute_force(b, skin, slow);
  EXPECT_GT(slow.size(), 50u);
  EXPECT_TRUE(same_pairs(fast, slow));
}
