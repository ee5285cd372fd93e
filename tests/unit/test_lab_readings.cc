// The volumetric-strain readings of a compression test (cases/scenes/lab_readings.h) against
// an analytic loading: linear elastic with E, nu (2D: eps_ax = sigma/E, eps_lat = -nu sigma/E),
// a crack strain eps_crack = -c (sigma - sigma_0)^2 on the lateral strain from sigma_0 on
// (dilatant, compression positive), so that the volumetric strain
//   eps_v = (1 - nu) sigma / E - c (sigma - sigma_0)^2
// reverses at d eps_v / d sigma = 0: sigma_cd = sigma_0 + (1 - nu) / (2 c E).
// Records every d_sigma up to the peak, then a post-peak stretch the readings must ignore.
#include <gtest/gtest.h>

#include <cmath>

#include "cases/scenes/lab_readings.h"

using cairn::volumetric_readings;
using cairn::VolumetricReadingOptions;

namespace
{
  constexpr double E = 75e9, nu = 0.38, peak = 200e6, d_sigma = 1e6;
  constexpr double sigma_0 = 90e6, sigma_cd = 160e6;
  const double     c = (1 - nu) / (2 * E * (sigma_cd - sigma_0)); // 1/Pa^2

  struct Loading
  {
    std::vector<double> s, e_ax, e_lat;
    std::size_t         peak_index = 0;
  };

  /// The analytic loading, noise of amplitude `a` (alternating sign per record) on the
  /// lateral strain; seating: a closure strain of the axial strain, 2e-5 complete at 10 MPa
  /// (below the reference window), and a constant offset.
  Loading
  loading(const double a = 0, const bool cracks = true)
  {
    Loading   l;
    const int n = static_cast<int>(std::lround(peak / d_sigma));
    for (int k = 0; k <= n; ++k)
      {
        const double s     = k * d_sigma;
        const double crack = cracks && s > sigma_0 ? -c * (s - sigma_0) * (s - sigma_0) : 0.0;
        l.s.push_back(s);
        l.e_ax.push_back(s / E + 2e-5 * std::min(s, 10e6) / 10e6 + 3e-6);
        l.e_lat.push_back(-nu * s / E + crack + (k % 2 == 0 ? a : -a));
      }
    l.peak_index = l.s.size() - 1;
    // Post-peak: the stress falls, the specimen dilates further.
    for (int k = 1; k <= 20; ++k)
      {
        l.s.push_back(peak - 5e6 * k);
        l.e_ax.push_back(l.e_ax[l.peak_index] + 1e-5 * k);
        l.e_lat.push_back(l.e_lat[l.peak_index] - 1e-4 * k);
      }
    return l;
  }
} // namespace

// Smooth curve: the threshold is the elastic floor, t = f (1 - nu) sigma_peak / E (the
// reference window 20-60 MPa is elastic, its level the seating offset), crossed at sigma* =
// sigma_0 + sqrt(t / c) (5.3 MPa above sigma_0); the reading is the first record past it: in
// (sigma*, sigma* + d_sigma]. The volumetric maximum of the sampled parabola is the record
// nearest sigma_cd: within d_sigma / 2.
TEST(LabReadings, SmoothCurveGivesTheAnalyticCrackDamageAndInitiation)
{
  const Loading                  l = loading();
  const VolumetricReadingOptions o;
  const auto r = volumetric_readings(l.s, l.e_ax, l.e_lat, l.peak_index, E, nu, o);
  EXPECT_TRUE(r.reversed);
  EXPECT_NEAR(r.crack_damage_stress, sigma_cd, 0.5 * d_sigma + 1.0);
  const double t = o.elastic_fraction * (1 - nu) * peak / E;
  EXPECT_NEAR(r.threshold, t, 1e-9 * t);
  EXPECT_LT(r.noise, 1e-12); // rounding of strains of order 1e-3
  const double sigma_star = sigma_0 + std::sqrt(t / c);
  EXPECT_GT(r.crack_initiation_stress, sigma_star);
  EXPECT_LE(r.crack_initiation_stress, sigma_star + d_sigma);
  // The crack volumetric strain itself: zero to rounding up to sigma_0, then the parabola.
  for (std::size_t k = 0; k <= l.peak_index; ++k)
    {
      const double s     = l.s[k];
      const double crack = s > sigma_0 ? -c * (s - sigma_0) * (s - sigma_0) : 0.0;
      if (s >= 10e6) // the closure below 10 MPa stays in the crack strain
        {
          EXPECT_NEAR(r.crack_volumetric[k], crack, 1e-12);
        }
    }
}

// The 3D elastic volumetric strain (1 - 2 nu) sigma / E is not this 2D assembly's: with it the
// "crack" strain would be a compaction nu sigma / E growing from the start. With the 2D
// (1 - nu) sigma / E the elastic loading without cracks has no crack initiation and no
// reversal before the peak.
TEST(LabReadings, ElasticLoadingHasNoCrackInitiation)
{
  const Loading l = loading(0, false);
  const auto    r = volumetric_readings(l.s, l.e_ax, l.e_lat, l.peak_index, E, nu);
  EXPECT_FALSE(r.reversed);
  EXPECT_DOUBLE_EQ(r.crack_damage_stress, peak);
  EXPECT_TRUE(std::isnan(r.crack_initiation_stress));
}

// Noise +-a per record: the r.m.s. on the window is a (to the window mean's a / N, N = 41
// records), the threshold 3a (above the elastic floor, 1.7e-6, for a = 1e-5). Three records
// in a row below -3a: the first of them has c (sigma - sigma_0)^2 > 2a at least (noise -a),
// and from c (sigma - sigma_0)^2 > 4a on every record is below: the reading lies in [sigma_0 +
// sqrt(2a/c), sigma_0 + sqrt(4a/c) + d_sigma], with 2 % slack on a for the window mean a/41.
// The volumetric maximum moves where the parabola is within 2a of its top: |sigma - sigma_cd|
// <= sqrt(2a/c) + d_sigma.
TEST(LabReadings, NoisyCurveReadsAboveThreeNoiseLevels)
{
  const double                   a = 1e-5;
  const Loading                  l = loading(a);
  const VolumetricReadingOptions o;
  const auto r = volumetric_readings(l.s, l.e_ax, l.e_lat, l.peak_index, E, nu, o);
  EXPECT_EQ(r.reference_records, 41u);
  EXPECT_NEAR(r.noise, a, 0.01 * a);
  EXPECT_NEAR(r.threshold, o.noise_factor * a, 0.03 * a);
  EXPECT_GE(r.crack_initiation_stress, sigma_0 + std::sqrt(2 * 0.98 * a / c));
  EXPECT_LE(r.crack_initiation_stress, sigma_0 + std::sqrt(4 * 1.02 * a / c) + d_sigma);
  EXPECT_NEAR(r.crack_damage_stress, sigma_cd, std::sqrt(2 * a / c) + d_sigma);
  EXPECT_TRUE(r.reversed);
}

// Without records in the reference window (or without a modulus) only the crack damage.
TEST(LabReadings, NoReferenceWindowGivesOnlyCrackDamage)
{
  const Loading            l = loading();
  VolumetricReadingOptions o;
  o.reference_low = o.reference_high = 0.0025; // 0.5 MPa: between two records
  auto r = volumetric_readings(l.s, l.e_ax, l.e_lat, l.peak_index, E, nu, o);
  EXPECT_TRUE(std::isnan(r.crack_initiation_stress));
  EXPECT_NEAR(r.crack_damage_stress, sigma_cd, 0.5 * d_sigma + 1.0);
  r = volumetric_readings(l.s, l.e_ax, l.e_lat, l.peak_index, 0.0, nu);
  EXPECT_TRUE(std::isnan(r.crack_initiation_stress));
  EXPECT_TRUE(r.crack_volumetric.empty());
}

// A single record's excursion below the threshold (70 MPa, above the window) is not a crack
// initiation, and a crack strain that departs and comes back above -threshold before the
// peak (the axial strain running ahead on the last records) keeps its reading: both as the
// smooth curve's, in (sigma*, sigma* + d_sigma].
TEST(LabReadings, SingleExcursionIsSkippedAndAReturnBeforeThePeakKept)
{
  Loading                        l = loading();
  const VolumetricReadingOptions o;
  const double                   t = o.elastic_fraction * (1 - nu) * peak / E;
  l.e_lat[70] -= 10 * t;
  for (std::size_t k = l.peak_index - 2; k <= l.peak_index; ++k)
    l.e_ax[k] += c * std::pow(l.s[k] - sigma_0, 2);
  const auto r = volumetric_readings(l.s, l.e_ax, l.e_lat, l.peak_index, E, nu, o);
  EXPECT_NEAR(r.threshold, t, 1e-9 * t);
  EXPECT_GT(r.crack_volumetric[l.peak_index], -r.threshold);
  const double sigma_star = sigma_0 + std::sqrt(t / c);
  EXPECT_GT(r.crack_initiation_stress, sigma_star);
  EXPECT_LE(r.crack_initiation_stress, sigma_star + d_sigma);
}
