#pragma once

#include <cmath>
#include <cstdint>

#include "../random.h"
#include "../vec.h"

namespace cairn::dem
{
  /**
   * @brief Grains for a grain-based bonded material: the plane cut into polygonal grains, and
   * the bonds between two balls of one grain made stronger than those across a grain boundary
   * (Potyondy 2010's grain-based model, Cho, Martin & Sego 2007's clusters: a broken boundary
   * leaves polygonal, interlocking faces instead of the round faces of two discs).
   *
   * The grains are the Voronoi cells of a jittered grid: one seed point per square of side h,
   * uniform in its square, drawn from a stream seeded by (seed, the square's indices). So the
   * grains have mean area h^2 exactly (one per square), need no list, and every rank finds the
   * same grain for the same point. The nearest seed of a point lies within sqrt(2) h of it (its
   * own square's seed does), so the squares two away in each direction are enough: a seed three
   * squares away is at least 2 h off.
   */
  struct Grains
  {
    double        size            = 0.0; ///< h (m), the side of a grain of mean area; 0: none
    double        strength_factor = 1.0; ///< a bond inside a grain: strengths times this
    std::uint64_t seed            = 1;

    bool
    on() const
    {
      return size > 0;
    }

    /// The seed point of square (i, j).
    Vec2
    seed_point(std::int64_t i, std::int64_t j) const
    {
      Random       rng(seed * 0xd1b54a32d192ed03ULL ^
                 (static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL) ^
                 (static_cast<std::uint64_t>(j) * 0xbf58476d1ce4e5b9ULL));
      const double u = rng.uniform(), v = rng.uniform();
      return Vec2((static_cast<double>(i) + u) * size, (static_cast<double>(j) + v) * size);
    }

    /// The grain of point x: the key of the square whose seed is nearest (ties to the first
    /// square in the scan, rows from the bottom).
    std::uint64_t
    grain_of(const Vec2 &x) const
    {
      const auto   i0   = static_cast<std::int64_t>(std::floor(x.x() / size));
      const auto   j0   = static_cast<std::int64_t>(std::floor(x.y() / size));
      double       best = INFINITY;
      std::int64_t bi = i0, bj = j0;
      for (std::int64_t j = j0 - 2; j <= j0 + 2; ++j)
        for (std::int64_t i = i0 - 2; i <= i0 + 2; ++i)
          if (const double d2 = (seed_point(i, j) - x).squaredNorm(); d2 < best)
            {
              best = d2;
              bi   = i;
              bj   = j;
            }
      return key(bi, bj);
    }

    static std::uint64_t
    key(std::int64_t i, std::int64_t j)
    {
      return (static_cast<std::uint64_t>(i) << 32) ^
             (static_cast<std::uint64_t>(j) & 0xffffffffULL);
    }
  };
} // namespace cairn::dem
