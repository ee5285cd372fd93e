#pragma once

namespace cairn::dem
{
  /// Young's modulus and Poisson's ratio of an isotropic elastic medium.
  struct Moduli
  {
    double youngs_modulus;
    double poisson_ratio;
  };

  /**
   * @brief The plane-strain moduli (E, nu of the 3D continuum that, in plane strain, has the
   * same Lame constants) of a 2D medium with the moduli E_2D, nu_2D measured on a 2D particle
   * assembly (REFERENCE.md 3.4): E = E_2D (1 + 2 nu_2D) / (1 + nu_2D)^2, nu = nu_2D / (1 + nu_2D).
   * Equivalently, a uniaxial test on a plane-strain specimen measures E_2D = E / (1 - nu^2) and
   * nu_2D = nu / (1 - nu).
   */
  inline Moduli
  plane_strain_moduli(const Moduli &m2d)
  {
    const double nu = m2d.poisson_ratio;
    return {m2d.youngs_modulus * (1 + 2 * nu) / ((1 + nu) * (1 + nu)), nu / (1 + nu)};
  }
} // namespace cairn::dem
