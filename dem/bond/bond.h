#pragma once

#include <cstdint>

#include "grains.h"

namespace cairn::dem
{
  /**
   * What every bond model shares: how a bond fails, the crack it leaves, the strengths drawn
   * at installation, and what the bond loop hands a model each step.
   *
   * Conventions (as for the contacts, dem/contact/kinematics.h): a bond joins balls a and b
   * (a the smaller id), n is the unit vector from a to b, t = perp(n) = (-n_y, n_x); a normal
   * force is positive in compression, a shear force is the force on b along t, a moment is the
   * moment on b (a gets the opposite force and moment about its own centre).
   */

  /// How a bond (or one element of it) failed.
  enum class BondFailure : std::uint8_t
  {
    none    = 0,
    tension = 1,
    shear   = 2
  };

  /// One crack: a broken bond, or a broken element of a flat joint; where, when and how (the
  /// crack of the seed's Fig. 4).
  struct Crack
  {
    std::uint64_t step;
    double        time;
    double        x, y;  ///< the crack's centre (m)
    double        angle; ///< orientation of the crack segment: perpendicular to the
                         ///< line of centres (rad, from the x axis)
    double       length; ///< the length of the broken section (m)
    BondFailure  mode;
    std::int64_t ball_a, ball_b;
  };

  /// Strengths of the bonds: normal distributions truncated at zero, drawn per bond from a
  /// stream seeded by (seed, ids of the two balls), so every rank draws the same numbers. With
  /// grains, a bond whose two balls' centres lie in one grain draws from the distributions
  /// times the grains' strength factor (the same stream).
  struct BondStrengths
  {
    double        tensile_mean = 0, tensile_std = 0; ///< Pa
    double        shear_mean = 0, shear_std = 0;     ///< Pa
    std::uint64_t seed = 1;
    Grains        grains;

    /// The strengths of a bond inside a grain.
    BondStrengths
    inside_grain() const
    {
      BondStrengths s = *this;
      s.tensile_mean *= grains.strength_factor;
      s.tensile_std *= grains.strength_factor;
      s.shear_mean *= grains.strength_factor;
      s.shear_std *= grains.strength_factor;
      return s;
    }
  };

  /// Stress corrosion's constants (Potyondy 2007, REFERENCE.md 7.3), the same for every model
  /// that corrodes: a bond's section (a parallel bond's radius, a flat-joint element's bonded
  /// length) recedes at beta_1 exp(beta_2 sigma / sigma_c) while its tensile stress sigma is
  /// above sigma_a (dem/bond/parallel_bond.h, dem/bond/flat_joint.h). beta_1 = 0: none.
  struct BondCorrosion
  {
    double beta_1            = 0.0; ///< m/s
    double beta_2            = 0.0; ///< -
    double activation_stress = 0.0; ///< sigma_a (Pa): no corrosion at or below it
  };

  /// The pair a bond is installed on: its overlap (negative across a gap) and the forces of
  /// its contact (zero unless it touches), which a bond that takes over the contact starts from,
  /// and its radii.
  struct BondedPair
  {
    double overlap = 0;    ///< R_a + R_b - |x_b - x_a| (m)
    double fn      = 0;    ///< the contact's normal force (N), compression positive
    double fs      = 0;    ///< the contact's shear force on b along t (N)
    double ra = 0, rb = 0; ///< the radii of a and b (m)
  };

  /// The relative motion of a bonded pair over one step (the bond loop's kinematics, on the
  /// mid-step frame as for the contacts, dem/forces.h).
  struct BondMotion
  {
    double ra, rb;  ///< radii (m)
    double overlap; ///< R_a + R_b - |x_b - x_a| at the end of the step (m)
    double du_n;    ///< normal displacement increment (m), closing positive
    double du_s;    ///< shear displacement increment of b relative to a along t (m)
    double dtheta;  ///< (omega_b - omega_a) dt (rad)
  };

  /// A crack as a model reports it: its mode, its centre's offset along t from the contact
  /// point (m), the length of the broken section (m) and the strain energy released (J).
  struct BondBreak
  {
    BondFailure mode;
    double      offset;
    double      length;
    double      energy;
  };
} // namespace cairn::dem
