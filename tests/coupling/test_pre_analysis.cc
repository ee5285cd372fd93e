// The elastic pre-analysis (coupling/pre_analysis.h) against Kirsch's field worked by hand.
// Under an isotropic in-situ stress p, sigma_r = p (1 - a^2/r^2), sigma_theta = p (1 + a^2/r^2),
// tau = 0 (REFERENCE.md 4.1): sigma1 - sigma3 = 2 p a^2 / r^2, above the level L for
// r < a sqrt(2 p / L). The search steps radii a + j 0.05 m, so the farthest radius above the
// level is the last such grid radius, and the band starts a margin beyond it. Tolerance 1e-9 m:
// the grid radii are sums of 0.05 m steps (a few hundred roundings of 1e-16 relative).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/pre_analysis.h"

using namespace cairn::coupling;

TEST(PreAnalysis, IsotropicStressReachesWhereKirschFallsBelowTheLevel)
{
  PreAnalysisInput in;
  in.radius = 10;
  in.sigma1 = in.sigma3   = 10e6;
  in.level                = 6e6;
  in.margin               = 2;
  const double      bound = 10 * std::sqrt(2 * 10e6 / 6e6);              // 18.257 m
  const double      last  = 10 + std::floor((bound - 10) / 0.05) * 0.05; // 18.25 m
  const PreAnalysis pre   = pre_analysis(in);
  EXPECT_NEAR(pre.r_in, last + 2, 1e-9);
  EXPECT_FALSE(pre.at_reach);
}

TEST(PreAnalysis, BelowTheLevelEverywhereTheZoneIsTheOpeningAndTheMargin)
{
  // The wall's sigma1 - sigma3 = 2 p: below a level of 3 p nothing exceeds it.
  PreAnalysisInput in;
  in.radius = 10;
  in.sigma1 = in.sigma3 = 10e6;
  in.level              = 30e6;
  in.margin             = 2;
  const PreAnalysis pre = pre_analysis(in);
  EXPECT_NEAR(pre.r_in, 12, 1e-12);
  EXPECT_FALSE(pre.at_reach);
}

TEST(PreAnalysis, AnInSituDeviatorAboveTheLevelIsCaughtAtTheReach)
{
  // sigma1 - sigma3 = 10 MPa far from the opening, the level 5 MPa: exceeded out to the
  // search's end, reach x a = 60 m; the farthest grid radius below 60 m is the last point.
  PreAnalysisInput in;
  in.radius             = 10;
  in.sigma1             = 20e6;
  in.sigma3             = 10e6;
  in.level              = 5e6;
  in.margin             = 2;
  const PreAnalysis pre = pre_analysis(in);
  EXPECT_TRUE(pre.at_reach);
  EXPECT_GT(pre.r_in, 60 - 0.05 + 2 - 1e-9);
  EXPECT_LT(pre.r_in, 60 + 2);
}
