#pragma once

#include <algorithm>
#include <cmath>

#include "../random.h"
#include "bond.h"

namespace cairn::dem
{
  /**
   * @brief PFC's contact-bond model in 2D (Potyondy & Cundall 2004, section 2.1; PFC2D 3.1):
   * a bond of vanishing size at the contact point that holds the linear contact spring
   * together, force only.
   *
   * While the bond is intact the pair's linear contact law is replaced by
   *   dF_n = k_n du_n (also in tension: the balls may separate), dF_s = -k_s du_s (no slip),
   * with k_n, k_s the linear contact law's stiffnesses and the forces starting from the
   * contact's forces when the bond is installed (a pair bonded across a gap starts at zero).
   * It breaks in tension when -F_n >= n_c and in shear when |F_s| >= s_c; then the pair is a
   * plain contact again (no tension, Coulomb slip) that starts from zero shear force (PFC
   * keeps the shear force after a shear break, up to the friction limit; dem::Simulation
   * hands the pair back to the contact list at the next rebuild, as a fresh contact, and in
   * the step of the break applies the contact's normal force k_n u_n of the released pair,
   * released_normal_stiffness()).
   *
   * Strengths are forces in PFC2D 3.1; cairn takes them as stresses over the section of a
   * parallel bond of the same radius multiplier, n_c = sigma_c A, s_c = tau_c A with
   * A = 2 lambda min(R_a, R_b) t, so that the two bond models take the same strength
   * parameters.
   */
  struct ContactBondLaw
  {
    static constexpr const char *name = "contact";
    /// While bonded the pair is out of the contact lists: the bond is the whole interaction.
    static constexpr bool holds_pair = true;

    double kn                = 0.0; ///< N/m, the linear contact law's
    double ks                = 0.0; ///< N/m
    double radius_multiplier = 1.0; ///< lambda, of the strength section

    struct State
    {
      double fn      = 0.0; ///< normal force (N), compression positive
      double fs      = 0.0; ///< shear force on b along t (N)
      double m       = 0.0; ///< moment on b: always 0 (a contact bond carries no moment)
      double sigma_c = 0.0; ///< tensile strength (Pa)
      double tau_c   = 0.0; ///< shear strength (Pa)
    };

    /// The strength section 1 / A, A = 2 lambda min(R_a, R_b) (unit thickness).
    struct Section
    {
      double inv_area;
    };

    Section
    section(double ra, double rb) const
    {
      const double rbar     = radius_multiplier * std::min(ra, rb);
      const double inv_rbar = 1 / rbar;
      return {0.5 * inv_rbar};
    }

    /// For the critical time step: the contact springs it holds (its pair is in no contact
    /// list), k_n + k_s (translation) and k_s r^2 (rotation).
    double
    translational_stiffness(const Section &) const
    {
      return kn + ks;
    }
    double
    rotational_stiffness(const Section &, double r) const
    {
      return ks * r * r;
    }

    /// A new bond takes over the contact's forces (none across a gap); strengths drawn
    /// tensile first, then shear.
    State
    install(Random &rng, const BondStrengths &strengths, const BondedPair &pair) const
    {
      State st;
      st.sigma_c = rng.normal_non_negative(strengths.tensile_mean, strengths.tensile_std);
      st.tau_c   = rng.normal_non_negative(strengths.shear_mean, strengths.shear_std);
      if (pair.overlap > 0)
        {
          st.fn = pair.fn;
          st.fs = pair.fs;
        }
      return st;
    }

    /// Advances the bond by one step; returns how it failed.
    BondFailure
    update(const Section &s, double du_n, double du_s, State &st) const
    {
      st.fn += kn * du_n;
      st.fs -= ks * du_s;
      if (-st.fn * s.inv_area >= st.sigma_c)
        return BondFailure::tension;
      if (std::abs(st.fs) * s.inv_area >= st.tau_c)
        return BondFailure::shear;
      return BondFailure::none;
    }

    /**
     * The bond loop's kernel: advances the bond by one step; on failure reports the crack
     * (at the contact point, as long as the mean radius) with the energy that vanishes with
     * the bond: its springs' less the contact spring the pair keeps (the overlap's), and
     * returns true: the bond is gone.
     */
    template <typename Report>
    bool
    step(const Section &s, const BondMotion &m, State &st, Report &&report) const
    {
      const BondFailure f = update(s, m.du_n, m.du_s, st);
      if (f == BondFailure::none)
        return false;
      report(BondBreak{f,
                       0.0,
                       0.5 * (m.ra + m.rb),
                       stored_energy(st) - (m.overlap > 0 ? 0.5 * kn * m.overlap * m.overlap : 0)});
      return true;
    }

    /// Normal stiffness of the contact a broken bond's pair is again (N/m).
    double
    released_normal_stiffness() const
    {
      return kn;
    }

    /// Elastic energy of the bonded contact's springs (J).
    double
    stored_energy(const State &st) const
    {
      return (kn > 0 ? 0.5 * st.fn * st.fn / kn : 0.0) + (ks > 0 ? 0.5 * st.fs * st.fs / ks : 0.0);
    }
    double
    stored_energy(double, double, const State &st) const
    {
      return stored_energy(st);
    }
  };
} // namespace cairn::dem
