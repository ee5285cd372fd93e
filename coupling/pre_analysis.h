#pragma once

namespace cairn::coupling
{
  /// The elastic pre-analysis of a circular opening: where the particle zone must reach.
  struct PreAnalysisInput
  {
    double radius = 0;             ///< a (m)
    double sigma1 = 0, sigma3 = 0; ///< in-situ stress, compression positive (Pa)
    double sigma1_angle  = 0;      ///< degrees from the x axis
    double poisson_ratio = 0.25;   ///< of Kirsch's field (the stresses do not depend on it)
    double level         = 0;      ///< crack-initiation level of sigma1 - sigma3 (Pa)
    double margin        = 0;      ///< added beyond the farthest point above the level (m)
    double reach         = 6;      ///< search out to reach x a
  };

  struct PreAnalysis
  {
    double r_in     = 0;     ///< the band's inner radius (m)
    bool   at_reach = false; ///< the level is still exceeded at the last radius searched
  };

  /**
   * @brief The inner radius of the band from Kirsch's elastic field (REFERENCE.md 4.1; the
   * far field's solution for a box of 20 a to about 1 %): the farthest point where
   * sigma1 - sigma3 exceeds the level (360 directions, radii a + j 0.05 m), plus the margin.
   * Where the level is still exceeded at `reach` a (the in-situ sigma1 - sigma3 itself at or
   * close to it), that is the radius, and `at_reach` says so.
   */
  PreAnalysis
  pre_analysis(const PreAnalysisInput &in);
} // namespace cairn::coupling
