#pragma once

#include <cstdint>
#include <vector>

#include "balls.h"
#include "domain.h"

namespace cairn::dem
{
  /// The pair of global ids that names a contact, smaller id first; sorts lexicographically.
  struct PairKey
  {
    BallId a, b;
    friend bool
    operator<(const PairKey &l, const PairKey &r)
    {
      return l.a < r.a || (l.a == r.a && l.b < r.b);
    }
    friend bool
    operator==(const PairKey &l, const PairKey &r)
    {
      return l.a == r.a && l.b == r.b;
    }
  };

  inline PairKey
  make_key(BallId p, BallId q)
  {
    return p < q ? PairKey{p, q} : PairKey{q, p};
  }

  /// A candidate pair of local ball indices; i is owned, j owned (j > i) or a ghost.
  struct CandidatePair
  {
    std::uint32_t i, j;
    PairKey       key;
  };

  /**
   * @brief Cell binning: all pairs closer than r_i + r_j + skin, sorted by PairKey.
   *
   * Cells are at least the largest reach (2 R_max + skin) wide, so a pair lies in the same or a
   * neighbouring cell. Ghosts are binned at x + ghost_shift. The sort by global ids makes the
   * order in which each ball's contact forces are summed independent of the local ordering and
   * of the decomposition (forces.h).
   */
  void
  find_pairs(const Balls &balls, double skin, double cell_size, std::vector<CandidatePair> &pairs);

  /// O(N^2) reference of find_pairs, for tests.
  void
  find_pairs_brute_force(const Balls &balls, double skin, std::vector<CandidatePair> &pairs);
} // namespace cairn::dem
