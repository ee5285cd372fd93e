#pragma once

#include <cmath>
#include <cstdint>

namespace cairn::dem
{
  /**
   * @brief A small, portable random stream (splitmix64): the same numbers on every platform,
   * compiler and rank, unlike the std distributions. A seed fixes a scene exactly.
   */
  class Random
  {
  public:
    explicit Random(std::uint64_t seed)
      : s_(seed)
    {}
    /// The stream's position: Random(state()) continues it exactly (checkpoints).
    std::uint64_t
    state() const
    {
      return s_;
    }
    std::uint64_t
    next()
    {
      std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
      z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    double
    uniform()
    {
      return (next() >> 11) * 0x1.0p-53;
    }
    /// Uniform in [a, b).
    double
    uniform(double a, double b)
    {
      return a + (b - a) * uniform();
    }
    /// Normal (mean, std) by Box-Muller.
    double
    normal(double mean, double std)
    {
      const double u1 = 1.0 - uniform(), u2 = uniform();
      return mean + std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
    }
    /// Normal truncated at zero (redrawn until >= 0), as PFC draws bond strengths.
    double
    normal_non_negative(double mean, double std)
    {
      if (std == 0)
        return std::max(0.0, mean);
      for (int k = 0; k < 1000; ++k)
        if (const double v = normal(mean, std); v >= 0)
          return v;
      return 0.0;
    }

  private:
    std::uint64_t s_;
  };
} // namespace cairn::dem
