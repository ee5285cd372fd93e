#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "../random.h"
#include "bond.h"

namespace cairn::dem
{
  /**
   * @brief Potyondy-Cundall (2004) parallel bond in 2D, unit thickness (REFERENCE.md 3.1).
   *
   * A cement of radius Rbar = lambda min(R_a, R_b) between two balls, in parallel with the
   * contact law:
   *   A = 2 Rbar t, I = (2/3) Rbar^3 t, kbar_n = Ebar / (R_a + R_b), kbar_s = kbar_n / ratio,
   *   dF_n = kbar_n A du_n (compression positive), dF_s = -kbar_s A du_s,
   *   dM = -kbar_n I dtheta, dtheta = (omega_b - omega_a) dt  (M is the moment on b; a gets -M),
   *   sigma_max = -F_n / A + |M| Rbar / I (tension positive), tau_max = |F_s| / A,
   *   tensile failure if sigma_max >= sigma_c, else shear failure if tau_max >= tau_c.
   * The forces start at zero when the bond is installed and grow incrementally with the
   * relative motion since then; sigma_c and tau_c are drawn per bond at installation.
   * The constants that depend on the radii (section()) are computed when the engine links a
   * bond to its balls and kept with it (BondStore::Bond::sec, dem/bond/models.h).
   */
  struct ParallelBondLaw
  {
    static constexpr const char *name = "parallel";
    /// The pair stays in the contact lists: the bond acts in parallel with the contact law.
    static constexpr bool holds_pair = false;

    double modulus           = 0.0; ///< Ebar_c (Pa)
    double stiffness_ratio   = 1.0; ///< kbar_n / kbar_s
    double radius_multiplier = 1.0; ///< lambda

    struct State
    {
      double fn      = 0.0; ///< normal force (N), compression positive
      double fs      = 0.0; ///< shear force on b along t (N)
      double m       = 0.0; ///< moment on b (N m)
      double sigma_c = 0.0; ///< tensile strength (Pa)
      double tau_c   = 0.0; ///< shear strength (Pa)
    };

    /// Section of the bond between balls of radii ra, rb.
    struct Section
    {
      double rbar, area, inertia, kn, ks; ///< kn, ks per unit area (Pa/m)
      double inv_area;                    ///< 1 / A
      double rbar_over_inertia;           ///< Rbar / I = 3 / (2 Rbar^2)
    };

    Section
    section(double ra, double rb) const
    {
      Section s;
      s.rbar    = radius_multiplier * std::min(ra, rb);
      s.area    = 2 * s.rbar;
      s.inertia = 2.0 / 3.0 * s.rbar * s.rbar * s.rbar;
      s.kn      = modulus / (ra + rb);
      s.ks      = s.kn / stiffness_ratio;
      // One division for both stress factors (the bond loop is division bound).
      const double inv_rbar = 1 / s.rbar;
      s.inv_area            = 0.5 * inv_rbar;
      s.rbar_over_inertia   = 1.5 * inv_rbar * inv_rbar;
      return s;
    }

    /// Normal and shear stiffness of the bond (N/m), for the critical time step.
    double
    normal_stiffness(double ra, double rb) const
    {
      const Section s = section(ra, rb);
      return s.kn * s.area;
    }

    /// For the critical time step: k_n A + k_s A (translation) and k_n I + k_s A r^2
    /// (rotation of the ball of radius r).
    double
    translational_stiffness(const Section &s) const
    {
      return (s.kn + s.ks) * s.area;
    }
    double
    rotational_stiffness(const Section &s, double r) const
    {
      return s.kn * s.inertia + s.ks * s.area * r * r;
    }

    /// A new bond: zero force, strengths drawn tensile first, then shear.
    State
    install(Random &rng, const BondStrengths &strengths, const BondedPair &) const
    {
      State st;
      st.sigma_c = rng.normal_non_negative(strengths.tensile_mean, strengths.tensile_std);
      st.tau_c   = rng.normal_non_negative(strengths.shear_mean, strengths.shear_std);
      return st;
    }

    /**
     * The bond loop's kernel: advances the bond by one step; on failure reports the crack
     * (at the contact point, as long as the mean radius, with the bond's strain energy) and
     * returns true: the bond is gone.
     */
    template <typename Report>
    bool
    step(const Section &s, const BondMotion &m, State &st, Report &&report) const
    {
      const BondFailure f = update(s, m.du_n, m.du_s, m.dtheta, st);
      if (f == BondFailure::none)
        return false;
      report(BondBreak{f, 0.0, 0.5 * (m.ra + m.rb), stored_energy(m.ra, m.rb, st)});
      return true;
    }

    /// Advances the bond by one step; returns how it failed (its forces are then meaningless).
    BondFailure
    update(double ra, double rb, double du_n, double du_s, double dtheta, State &st) const
    {
      return update(section(ra, rb), du_n, du_s, dtheta, st);
    }

    /// The same with the section of the pair already computed.
    BondFailure
    update(const Section &s, double du_n, double du_s, double dtheta, State &st) const
    {
      st.fn += s.kn * s.area * du_n;
      st.fs -= s.ks * s.area * du_s;
      st.m -= s.kn * s.inertia * dtheta;
      if (tensile_stress(s, st) >= st.sigma_c)
        return BondFailure::tension;
      if (std::abs(st.fs) * s.inv_area >= st.tau_c)
        return BondFailure::shear;
      return BondFailure::none;
    }

    static double
    tensile_stress(const Section &s, const State &st)
    {
      return -st.fn * s.inv_area + std::abs(st.m) * s.rbar_over_inertia;
    }

    /// Elastic energy stored in the bond (J).
    double
    stored_energy(double ra, double rb, const State &st) const
    {
      const Section s = section(ra, rb);
      return 0.5 * st.fn * st.fn / (s.kn * s.area) + 0.5 * st.fs * st.fs / (s.ks * s.area) +
             0.5 * st.m * st.m / (s.kn * s.inertia);
    }
  };

} // namespace cairn::dem
