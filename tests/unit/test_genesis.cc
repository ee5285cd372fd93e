// Periodic specimen genesis and tiling: the cell reaches its porosity and stress
// targets, checked by a brute-force Love-Weber sum over the returned balls, and a 2 x 2 tiling
// of the cell has exactly the cell's periodic-image contacts at its seams.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "dem/error.h"
#include "dem/lab/genesis.h"

using namespace cairn;
using namespace cairn::dem;

namespace
{
  constexpr double kn = 2e10; // N/m, the seed material's contact stiffness

  SpecimenParameters
  cell_parameters()
  {
    // The seed material's radii (uniform in [0.16, 0.24] m) in a 6 m x 5 m cell: ~200 balls.
    SpecimenParameters p;
    p.width            = 6;
    p.height           = 5;
    p.rmin             = 0.16;
    p.rmax             = 0.24;
    p.density          = 2700;
    p.porosity         = 0.16;
    p.isotropic_stress = 0.1e6;
    p.seed             = 5;
    p.max_steps        = 200000;
    return p;
  }

  /// One cell for all tests (genesis is the slow part).
  const Specimen &
  cell()
  {
    static const Specimen s = [] {
      LinearLaw law;
      law.kn = kn;
      law.ks = kn;
      law.mu = 0.5;
      return make_periodic_specimen(MPI_COMM_WORLD,
                                    cell_parameters(),
                                    SimulationParameters{},
                                    law,
                                    [](const Simulation &, const char *) {});
    }();
    return s;
  }

  /// Shift (in cell lengths) of the minimum image of b - a, and the image difference.
  Vec2
  image(const Vec2 &d, const Vec2 &L, int &sx, int &sy)
  {
    sx = int(std::round(d.x() / L.x()));
    sy = int(std::round(d.y() / L.y()));
    return Vec2(d.x() - sx * L.x(), d.y() - sy * L.y());
  }

  bool
  touching(const Balls::Record &a, const Balls::Record &b, const Vec2 &d)
  {
    const double r = a.radius + b.radius;
    return d.squaredNorm() < r * r;
  }
} // namespace

TEST(PeriodicGenesis, ReachesPorosityAndStress)
{
  const Specimen &s = cell();
  const auto      p = cell_parameters();
  ASSERT_GT(s.balls.size(), 150u);
  for (const auto &b : s.balls)
    {
      EXPECT_GE(b.x.x(), s.lo.x());
      EXPECT_LT(b.x.x(), s.hi.x());
      EXPECT_GE(b.x.y(), s.lo.y());
      EXPECT_LT(b.x.y(), s.hi.y());
    }
  // Independent Love-Weber mean stress of the returned cell: p = (1/2A) sum_c |d| f_n with
  // f_n = k_n overlap (frictionless genesis: no shear force), every pair once by minimum image.
  const Vec2 L   = s.hi - s.lo;
  double     sum = 0;
  for (std::size_t i = 0; i < s.balls.size(); ++i)
    for (std::size_t j = i + 1; j < s.balls.size(); ++j)
      {
        int        sx, sy;
        const Vec2 d = image(s.balls[j].x - s.balls[i].x, L, sx, sy);
        if (touching(s.balls[i], s.balls[j], d))
          sum += d.norm() * kn * (s.balls[i].radius + s.balls[j].radius - d.norm());
      }
  const double mean_stress = sum / (2 * L.x() * L.y());
  int          rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("periodic cell: %zu balls, porosity %.4f, mean stress %.4g Pa (engine %.4g), "
                "%ld floaters removed, %llu steps\n",
                s.balls.size(),
                s.porosity,
                mean_stress,
                s.mean_stress,
                s.floaters_removed,
                static_cast<unsigned long long>(s.steps));
  // The genesis stops when the mean stress is within Specimen/stress tolerance (5 %) of the
  // target; it accepts up to twice that with a warning.
  EXPECT_LT(std::abs(mean_stress / p.isotropic_stress - 1), 2 * p.stress_tolerance)
    << "mean stress " << mean_stress;
  // The same sum as the engine's (same positions and formula; only the wrap into the cell
  // changes the last bits): 1e-6.
  EXPECT_NEAR(mean_stress / s.mean_stress, 1.0, 1e-6);
  // Frictionless polydisperse discs jam at a packing fraction of about 0.84 (O'Hern et al.
  // 2003, bidisperse 1:1.4 discs, phi_J = 0.842), porosity 0.16; at p / k_n ~ 5e-6 the cell is
  // within 1e-4 of jamming and the finite-size scatter of phi_J for ~200 discs is about 0.01.
  // The packing's porosity (the removed floaters counted back in at the mean ball area) must
  // be within 0.02 of 0.16, and the floaters removed leave at most 0.04 more.
  double r2 = 0;
  for (const auto &b : s.balls)
    r2 += b.radius * b.radius / s.balls.size();
  const double packing = s.porosity - s.floaters_removed * M_PI * r2 / (L.x() * L.y());
  EXPECT_NEAR(packing, p.porosity, 0.02);
  EXPECT_LT(s.porosity, packing + 0.04);
  EXPECT_NEAR(s.porosity, porosity(s.balls, s.lo, s.hi), 1e-12);
}

TEST(PeriodicGenesis, TilingHasNoSeams)
{
  const Specimen   &s     = cell();
  const Vec2        L     = s.hi - s.lo;
  const auto        tiled = tile_specimen(s, s.lo, s.lo + 2 * L, {});
  const std::size_t n     = s.balls.size();
  ASSERT_EQ(tiled.size(), 4 * n);
  std::set<BallId> ids;
  for (const auto &b : tiled)
    ids.insert(b.id);
  EXPECT_EQ(ids.size(), tiled.size());
  EXPECT_EQ(*ids.begin(), 0);
  EXPECT_EQ(*ids.rbegin(), static_cast<BallId>(4 * n - 1));

  // The cell's touching pairs by their image shift (sx, sy): in a 2 x 2 tiling a pair with
  // shift s has (2 - |sx|)(2 - |sy|) copies, those with sx != 0 cross the vertical seam, those
  // with sy != 0 the horizontal one. Counts must be equal exactly.
  long             expect_total = 0, expect_vertical = 0, expect_horizontal = 0, across_faces = 0;
  std::vector<int> coordination(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      {
        int        sx, sy;
        const Vec2 d = image(s.balls[j].x - s.balls[i].x, L, sx, sy);
        if (!touching(s.balls[i], s.balls[j], d))
          continue;
        ++coordination[i];
        ++coordination[j];
        expect_total += (2 - std::abs(sx)) * (2 - std::abs(sy));
        expect_vertical += sx != 0 ? 2 - std::abs(sy) : 0;
        expect_horizontal += sy != 0 ? 2 - std::abs(sx) : 0;
        across_faces += sx != 0 || sy != 0;
      }
  ASSERT_GT(across_faces, 10); // the check below would be empty otherwise
  const Vec2       mid   = s.lo + L;
  long             total = 0, vertical = 0, horizontal = 0;
  std::vector<int> tiled_coordination(tiled.size(), 0);
  for (std::size_t i = 0; i < tiled.size(); ++i)
    for (std::size_t j = i + 1; j < tiled.size(); ++j)
      {
        const Vec2 d = tiled[j].x - tiled[i].x;
        if (!touching(tiled[i], tiled[j], d))
          continue;
        ++total;
        ++tiled_coordination[i];
        ++tiled_coordination[j];
        vertical += (tiled[i].x.x() < mid.x()) != (tiled[j].x.x() < mid.x());
        horizontal += (tiled[i].x.y() < mid.y()) != (tiled[j].x.y() < mid.y());
      }
  EXPECT_EQ(total, expect_total);
  EXPECT_EQ(vertical, expect_vertical);
  EXPECT_EQ(horizontal, expect_horizontal);
  // Per unit length: the seams (length 2 L) carry as many pairs as two cell faces, less the
  // pairs that would cross at a corner of the tiling's outer boundary.
  // Every ball farther than a ball diameter from the outer boundary, seam balls included, has
  // exactly the coordination of its original in the periodic cell. Tiled ids run copy by copy
  // in the cell's id order, so the original of tiled ball k is k mod n.
  double rmax = 0;
  for (const auto &b : s.balls)
    rmax = std::max(rmax, b.radius);
  long checked = 0;
  for (std::size_t k = 0; k < tiled.size(); ++k)
    {
      const Vec2 &x = tiled[k].x;
      if (x.x() < s.lo.x() + 2 * rmax || x.x() > s.lo.x() + 2 * L.x() - 2 * rmax ||
          x.y() < s.lo.y() + 2 * rmax || x.y() > s.lo.y() + 2 * L.y() - 2 * rmax)
        continue;
      ++checked;
      EXPECT_EQ(tiled_coordination[k], coordination[k % n]) << "tiled ball " << k;
    }
  EXPECT_GT(checked, long(2 * n));
}

TEST(PeriodicGenesis, TileKeepsACutOut)
{
  const Specimen &s = cell();
  const Vec2      c(7, 4);
  const auto      disc =
    tile_specimen(s, Vec2(1, -2), Vec2(13, 10), [&](const Vec2 &x) { return (x - c).norm() < 5; });
  // Area pi 25 at porosity ~0.16 of balls of mean R^2 = 0.0403 m^2: ~165 balls.
  EXPECT_GT(disc.size(), 120u);
  for (std::size_t k = 0; k < disc.size(); ++k)
    {
      EXPECT_EQ(disc[k].id, static_cast<BallId>(k));
      EXPECT_LT((disc[k].x - c).norm(), 5);
    }
  // Deterministic: the same call gives the same balls.
  const auto again =
    tile_specimen(s, Vec2(1, -2), Vec2(13, 10), [&](const Vec2 &x) { return (x - c).norm() < 5; });
  ASSERT_EQ(again.size(), disc.size());
  for (std::size_t k = 0; k < disc.size(); ++k)
    EXPECT_EQ(again[k].x, disc[k].x);
  EXPECT_THROW(tile_specimen(s, Vec2(1, 1), Vec2(1, 2), {}), InputError);
}

// Specimen/floaters = keep: the floaters left after the growth rounds stay and are grown at the
// end until they touch their cage. Checked on the same cell as above: the ball count is
// conserved (the removing variant's balls plus those it removed: both place the same balls),
// every ball then touches at least min_contacts others or lies within a bond gap of them
// (brute force over the minimum images, independent of the engine's contact list), except
// floaters pinched between two balls that overlap them (their cage is no larger than they
// are, so they cannot grow; about 1 % of the balls: at most 2 %), and the
// installed stress is kept: the grown balls overlap their cage by 1e-9 R, and the few light
// contacts of the floaters moved to their cage centres are lost (measured 9e-6 of the stress),
// so within 1e-3 of the engine's value before the growth. A growth that overlapped its cage by
// even 1e-4 R, 20 times the mean overlap at this stress (p 2R / k_n ~ 5e-6 R), would raise the
// stress by several per cent.
TEST(PeriodicGenesis, KeptFloatersTouchTheirCages)
{
  SpecimenParameters p = cell_parameters();
  p.keep_floaters      = true;
  LinearLaw law;
  law.kn           = kn;
  law.ks           = kn;
  law.mu           = 0.5;
  const Specimen k = make_periodic_specimen(
    MPI_COMM_WORLD, p, SimulationParameters{}, law, [](const Simulation &, const char *) {});
  const Specimen &r = cell();
  ASSERT_GT(r.floaters_removed, 0) << "the cell has no floaters: the check below is empty";
  EXPECT_EQ(k.floaters_removed, 0);
  EXPECT_EQ(k.balls.size(), r.balls.size() + r.floaters_removed);
  EXPECT_GT(k.floaters_grown, 0);
  // A gap of 1e-8 R_min (the cage centre is found to 1e-10 R; bond gaps are far wider).
  const double     gap = 1e-8 * p.rmin;
  const Vec2       L   = k.hi - k.lo;
  std::vector<int> near(k.balls.size(), 0), pinching(k.balls.size(), 0);
  double           sum = 0;
  for (std::size_t i = 0; i < k.balls.size(); ++i)
    for (std::size_t j = i + 1; j < k.balls.size(); ++j)
      {
        int          sx, sy;
        const Vec2   d = image(k.balls[j].x - k.balls[i].x, L, sx, sy);
        const double g = d.norm() - k.balls[i].radius - k.balls[j].radius;
        if (g < gap)
          ++near[i], ++near[j];
        if (g < 0)
          {
            sum += d.norm() * kn * -g;
            // Overlaps beyond the 1e-9 R of a grown ball's touch.
            if (g < -1e-8 * p.rmin)
              ++pinching[i], ++pinching[j];
          }
      }
  long short_of_contacts = 0, pinched = 0;
  for (std::size_t i = 0; i < k.balls.size(); ++i)
    if (near[i] < p.min_contacts)
      {
        ++short_of_contacts;
        pinched += pinching[i] >= 2;
      }
  EXPECT_EQ(short_of_contacts, pinched) << "a floater left short of its cage";
  EXPECT_LE(pinched, 0.02 * k.balls.size());
  const double mean_stress = sum / (2 * L.x() * L.y());
  EXPECT_LT(std::abs(mean_stress / p.isotropic_stress - 1), 2 * p.stress_tolerance)
    << "mean stress " << mean_stress;
  EXPECT_NEAR(mean_stress / k.mean_stress, 1.0, 1e-3);
}
