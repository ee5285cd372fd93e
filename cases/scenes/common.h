#pragma once

#include <cstdint>

namespace cairn
{
  /**
   * @brief A small, portable random stream (splitmix64): the same numbers on every platform,
   * compiler and rank, unlike std::uniform_real_distribution. Scenes use it so that a seed
   * fixes the scene exactly.
   */
  class Random
  {
  public:
    explicit Random(std::uint64_t seed) : s_(seed) {}
    std::uint64_t next()
    {
      std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
      z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    double uniform() { return (next() >> 11) * 0x1.0p-53; }
    /// Uniform in [a, b).
    double uniform(double a, double b) { return a + (b - a) * uniform(); }

  private:
    std::uint64_t s_;
  };
} // namespace cairn
