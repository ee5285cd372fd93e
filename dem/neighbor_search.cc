#include "neighbor_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cairn::dem
{
  namespace
  {
    Vec2
    binned_position(const Balls &balls, std::size_t i)
    {
      return i < balls.n_owned ? balls.x[i] :
                                 Vec2(balls.x[i] + balls.ghost_shift[i - balls.n_owned]);
    }

    bool
    close(const Balls &balls, std::size_t i, std::size_t j, double skin)
    {
      const Vec2   d = binned_position(balls, j) - binned_position(balls, i);
      const double r = balls.radius[i] + balls.radius[j] + skin;
      return d.squaredNorm() < r * r;
    }
  } // namespace

  void
  find_pairs(const Balls                &balls,
             const double                skin,
             const double                cell_size,
             std::vector<CandidatePair> &pairs)
  {
    pairs.clear();
    const std::size_t n = balls.size();
    if (balls.n_owned == 0)
      return;
    Vec2 lo = binned_position(balls, 0), hi = lo;
    for (std::size_t i = 1; i < n; ++i)
      {
        const Vec2 p = binned_position(balls, i);
        lo           = lo.cwiseMin(p);
        hi           = hi.cwiseMax(p);
      }
    // The grid is capped at 4 cells per ball (plus 64), by making the cells larger (any size
    // of at least the reach finds every pair): an absurd extent against the cell size (a ball
    // far away, a huge domain against tiny radii) would otherwise allocate nx*ny cells.
    const double ex = hi.x() - lo.x(), ey = hi.y() - lo.y();
    if (!std::isfinite(ex) || !std::isfinite(ey))
      throw std::runtime_error("neighbour search: a ball position is not finite (the run is "
                               "unstable)");
    const double cap = 4.0 * static_cast<double>(n) + 64;
    auto   cells = [&](double s) { return (std::floor(ex / s) + 1) * (std::floor(ey / s) + 1); };
    double h     = cell_size;
    if (!(cells(h) <= cap))
      {
        h = std::max(h, std::sqrt(ex * ey / cap));
        while (!(cells(h) <= cap))
          h *= 2;
      }
    const long nx = std::max(1L, static_cast<long>(ex / h) + 1);
    const long ny = std::max(1L, static_cast<long>(ey / h) + 1);
    // Counting sort of the balls into cells (CSR layout).
    std::vector<std::uint32_t> cell_of(n), start(nx * ny + 1, 0), members(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        const Vec2 p  = binned_position(balls, i);
        const long cx = std::min(nx - 1, static_cast<long>((p.x() - lo.x()) / h));
        const long cy = std::min(ny - 1, static_cast<long>((p.y() - lo.y()) / h));
        cell_of[i]    = static_cast<std::uint32_t>(cy * nx + cx);
        ++start[cell_of[i] + 1];
      }
    for (long c = 0; c < nx * ny; ++c)
      start[c + 1] += start[c];
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    }
    pairs.reserve(4 * balls.n_owned);
    for (std::uint32_t i = 0; i < balls.n_owned; ++i)
      {
        const long cx = cell_of[i] % nx, cy = cell_of[i] / nx;
        for (long dy = -1; dy <= 1; ++dy)
          for (long dx = -1; dx <= 1; ++dx)
            {
              const long x = cx + dx, y = cy + dy;
              if (x < 0 || y < 0 || x >= nx || y >= ny)
                continue;
              const long c = y * nx + x;
              for (std::uint32_t k = start[c]; k < start[c + 1]; ++k)
                {
                  const std::uint32_t j = members[k];
                  if (j < balls.n_owned && j <= i)
                    continue;
                  if (close(balls, i, j, skin))
                    pairs.push_back({i, j, make_key(balls.id[i], balls.id[j])});
                }
            }
      }
    std::sort(pairs.begin(), pairs.end(), [](const CandidatePair &l, const CandidatePair &r) {
      return l.key < r.key || (l.key == r.key && l.i < r.i);
    });
  }

  void
  find_pairs_brute_force(const Balls &balls, const double skin, std::vector<CandidatePair> &pairs)
  {
    pairs.clear();
    for (std::uint32_t i = 0; i < balls.n_owned; ++i)
      for (std::uint32_t j = i + 1; j < balls.size(); ++j)
        if (close(balls, i, j, skin))
          pairs.push_back({i, j, make_key(balls.id[i], balls.id[j])});
    std::sort(pairs.begin(), pairs.end(), [](const CandidatePair &l, const CandidatePair &r) {
      return l.key < r.key || (l.key == r.key && l.i < r.i);
    });
  }
} // namespace cairn::dem
