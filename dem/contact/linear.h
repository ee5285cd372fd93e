#pragma once

#include <cmath>

#include "kinematics.h"

namespace cairn::dem
{
  /**
   * @brief Linear contact with Coulomb slip (PFC linear model, REFERENCE.md 3).
   *
   * F_n = k_n u_n (no tension: the loop only calls it while u_n > 0);
   * F_s^{new} = F_s - k_s du_s, capped at |F_s| <= mu F_n (slip).
   * Shear history is the scalar F_s along the current tangent: in 2D that is the rotated shear
   * force of PFC without an explicit rotation step.
   */
  struct LinearLaw
  {
    static constexpr const char *name = "linear";

    /// History of one contact. Default-constructed = a fresh contact.
    struct State
    {
      double fs = 0.0;
    };

    double kn = 0.0; ///< normal stiffness (N/m)
    double ks = 0.0; ///< shear stiffness (N/m)
    double mu = 0.0; ///< friction coefficient (-)

    /// Stiffness bound for the critical time step (instantaneous stiffness).
    double
    normal_stiffness() const
    {
      return kn;
    }
    double
    shear_stiffness() const
    {
      return ks;
    }

    ContactForce
    compute(const ContactKinematics &k, State &s) const
    {
      const double fn  = kn * k.overlap;
      double       fs  = s.fs - ks * k.shear_increment;
      const double cap = mu * fn;
      if (std::abs(fs) > cap)
        fs = std::copysign(cap, fs);
      s.fs = fs;
      return {fn, fs};
    }

    /// Energy dissipated by Coulomb slip in the step that took `before` to `after` (J, energy
    /// tracking only): |F_s| times the slip increment (|F_s trial| - mu F_n)/k_s when capped.
    double
    slip_work(const ContactKinematics &k, const State &before, const State &after) const
    {
      if (!(ks > 0))
        return 0.0;
      const double trial = std::abs(before.fs - ks * k.shear_increment);
      const double fs    = std::abs(after.fs);
      return trial > fs ? fs * (trial - fs) / ks : 0.0;
    }

    /// Elastic energy stored in the contact (J), for energy balances.
    double
    stored_energy(const ContactKinematics &k, const State &s) const
    {
      return 0.5 * kn * k.overlap * k.overlap + (ks > 0 ? 0.5 * s.fs * s.fs / ks : 0.0);
    }
  };
} // namespace cairn::dem
