// The laboratory readings of crack damage and crack initiation from the volumetric strain of a
// compression test (Brace et al. 1966; Martin & Chandler 1994; Eberhardt et al. 1998), on the
// loading's histories: axial stress, axial and lateral strain (compression positive). Pure
// functions, no deal.II.
//
// The 2D assembly's volumetric strain is its areal strain eps_v = eps_ax + eps_lat. Its
// elastic part under the uniaxial test's stress (sigma_ax = sigma, sigma_lat = 0): the lab
// measures E = d sigma / d eps_ax and nu = -d eps_lat / d eps_ax on this very loading (the 2D
// moduli E_2D, nu_2D of the assembly), so eps_ax = sigma / E, eps_lat = -nu sigma / E and
//   eps_v,elastic = (1 - nu) sigma / E.
// The 3D formula (1 - 2 nu) sigma / E counts two lateral strains and does not apply: there is
// one lateral direction. (Read as a plane-strain continuum of E_ps, nu_ps, E_2D = E_ps/(1 -
// nu_ps^2) and nu_2D = nu_ps/(1 - nu_ps) give (1 - nu_2D)/E_2D = (1 - 2 nu_ps)(1 + nu_ps)/E_ps,
// the plane-strain areal compliance under an in-plane uniaxial stress: the same number.) Under a
// constant lateral stress (the biaxial test) the increments obey the same law, d eps_v = (1 - nu) d
// sigma_ax / E, and the confinement's share is a constant, removed with the reference level below.
//
// Crack volumetric strain: eps_v,crack = eps_v - (1 - nu) sigma / E - its mean on the reference
// window (stresses between reference_low and reference_high of the peak, before the peak: the
// elastic stretch, the seating and crack closure removed with the mean). Cracks opening
// parallel to the axial load dilate the specimen: eps_v,crack < 0 (compression positive).
//   - crack damage sigma_cd: the stress at the reversal of the total volumetric strain, its
//     maximum compaction (the maximum of eps_v up to the peak);
//   - crack initiation sigma_ci: the stress at the first record above the reference window
//     that starts `persistence` (3) records in a row with the crack volumetric strain below
//     -threshold, threshold = max(noise_factor x its root mean square deviation on the
//     reference window, elastic_fraction x the elastic eps_v at the peak): beyond the scatter
//     of the elastic stretch (three deviations: a Gaussian scatter passes it once in 700
//     records, three records in a row once in 4e8; a single record's excursion is not read), and
//     beyond rounding on a smooth or purely elastic curve (no reading there). On a smooth
//     curve, a crack strain growing as c (sigma - sigma_0)^2 is read at sigma_0 +
//     sqrt(threshold / c): the reading lags the onset by the stress the crack strain needs to
//     reach the threshold. A threshold set as a share of the dilation at the peak instead
//     would lag by sqrt(share) (sigma_peak - sigma_0) (a 2 % share: 0.14 of it).
//   Both are record values (no interpolation): one record's stress step is their resolution.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace cairn
{
  struct VolumetricReadingOptions
  {
    double reference_low    = 0.1;  ///< the reference window's stresses, fractions of the peak
    double reference_high   = 0.3;  ///<
    double noise_factor     = 3;    ///< threshold: this many r.m.s. deviations on the window,
    double elastic_fraction = 1e-3; ///< at least this share of the elastic eps_v at the peak
    unsigned int persistence = 3; ///< records in a row below -threshold
  };

  struct VolumetricReadings
  {
    double              crack_damage_stress     = NAN; ///< stress at the maximum of eps_v
    std::size_t         crack_damage_index      = 0;
    bool                reversed                = false; ///< the maximum is before the peak record
    double              crack_initiation_stress = NAN;   ///< NaN: the threshold is never passed
    std::size_t         crack_initiation_index  = 0;
    double              reference = NAN; ///< mean of eps_v - (1 - nu) sigma / E on the window
    double              noise     = NAN; ///< its r.m.s. deviation there
    double              threshold = NAN;
    std::size_t         reference_records = 0;
    std::vector<double> volumetric;       ///< eps_v = eps_ax + eps_lat per record
    std::vector<double> crack_volumetric; ///< eps_v,crack per record (reference removed)
  };

  /// The readings of the records 0..peak_index of a loading (stress `s`, strains `e_ax`,
  /// `e_lat`, compression positive) with the moduli E, nu measured on it. Without records in
  /// the reference window or with E <= 0 only the crack damage is read.
  inline VolumetricReadings
  volumetric_readings(const std::vector<double>      &s,
                      const std::vector<double>      &e_ax,
                      const std::vector<double>      &e_lat,
                      const std::size_t               peak_index,
                      const double                    E,
                      const double                    nu,
                      const VolumetricReadingOptions &o = {})
  {
    VolumetricReadings r;
    const std::size_t  n = std::min({s.size(), e_ax.size(), e_lat.size()});
    if (n == 0 || peak_index >= n)
      return r;
    const double peak = s[peak_index];
    r.volumetric.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      r.volumetric[k] = e_ax[k] + e_lat[k];
    r.crack_damage_index = 0;
    for (std::size_t k = 1; k <= peak_index; ++k)
      if (r.volumetric[k] > r.volumetric[r.crack_damage_index])
        r.crack_damage_index = k;
    r.crack_damage_stress = s[r.crack_damage_index];
    r.reversed            = r.crack_damage_index < peak_index;
    if (!(E > 0))
      return r;
    r.crack_volumetric.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      r.crack_volumetric[k] = r.volumetric[k] - (1 - nu) * s[k] / E;
    double sum = 0;
    for (std::size_t k = 0; k <= peak_index; ++k)
      if (s[k] >= o.reference_low * peak && s[k] <= o.reference_high * peak)
        {
          sum += r.crack_volumetric[k];
          ++r.reference_records;
        }
    if (r.reference_records == 0)
      {
        r.crack_volumetric.clear();
        return r;
      }
    r.reference = sum / r.reference_records;
    double var  = 0;
    for (std::size_t k = 0; k <= peak_index; ++k)
      if (s[k] >= o.reference_low * peak && s[k] <= o.reference_high * peak)
        var += std::pow(r.crack_volumetric[k] - r.reference, 2);
    r.noise = std::sqrt(var / r.reference_records);
    for (double &c : r.crack_volumetric)
      c -= r.reference;
    r.threshold =
      std::max(o.noise_factor * r.noise, o.elastic_fraction * std::abs((1 - nu) * peak / E));
    // The first record above the reference window that starts `persistence` records in a row
    // below -threshold (before or at the peak).
    std::size_t start = 0;
    for (std::size_t k = 0; k <= peak_index; ++k)
      if (s[k] <= o.reference_high * peak)
        start = k + 1;
    const std::size_t m = std::max<std::size_t>(1, o.persistence);
    std::size_t       run = 0;
    for (std::size_t k = start; k <= peak_index; ++k)
      {
        run = r.crack_volumetric[k] < -r.threshold ? run + 1 : 0;
        if (run == m)
          {
            r.crack_initiation_index  = k + 1 - m;
            r.crack_initiation_stress = s[k + 1 - m];
            break;
          }
      }
    return r;
  }
} // namespace cairn
