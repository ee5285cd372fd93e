#pragma once

namespace cairn::dem
{
  /**
   * @brief What a contact law sees of one contact in one step, in the contact frame.
   *
   * Frame: n is the unit normal from body a to body b, t = perp(n). The law never sees positions
   * or ball indices; the force loop (dem/forces.h) computes these numbers and applies the result.
   * Sign conventions:
   *  - overlap > 0 when the bodies interpenetrate (the loop calls the law only then);
   *  - shear_increment = relative tangential displacement of b's contact point with respect to
   *    a's along t in this step, (v_b - v_a).t dt - (omega_a d_a + omega_b d_b) dt;
   *  - the law returns fn (compression positive, pushes b along +n) and fs (the shear force on b
   *    along t; a gets -fs t).
   */
  struct ContactKinematics
  {
    double overlap;         ///< u_n at the end of the step (m), > 0
    double overlap_rate;    ///< d(overlap)/dt over the step (m/s)
    double shear_increment; ///< du_s over the step (m)
    double dt;              ///< time step (s)
  };

  /// What a contact law returns; see ContactKinematics for the signs.
  struct ContactForce
  {
    double fn; ///< normal force (N), >= 0 for laws without tension
    double fs; ///< shear force on b along t (N)
  };
} // namespace cairn::dem
