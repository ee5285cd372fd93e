#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <cmath>

namespace cairn::fem
{
  /**
   * @brief Kirsch's solution for a circular hole of radius a in an infinite
   * plate under a uniform far-field stress, plane strain (REFERENCE.md 4.1).
   *
   * Inputs follow the rock-mechanics convention (compression positive): the
   * major far-field stress p1 acts at angle `angle` (radians, counter-clockwise
   * from the x axis), the minor p3 perpendicular to it. The displacement is the
   * one caused by the excavation (zero before the hole is cut, zero at
   * infinity). The polar components are invariant under rotation of the
   * frame, so the formulas of REFERENCE 4.1 are used with theta - angle.
   */
  struct KirschSolution
  {
    double a;             ///< hole radius [m]
    double p1;            ///< major far-field stress, compression positive [Pa]
    double p3;            ///< minor far-field stress, compression positive [Pa]
    double angle;         ///< direction of p1 from the x axis [rad]
    double shear_modulus; ///< G [Pa]
    double poisson_ratio; ///< nu (plane strain)

    /// Polar stress components, compression positive.
    struct Polar
    {
      double sigma_r, sigma_theta, tau_rtheta;
    };
    /// Polar displacement: u_r outward, u_theta counter-clockwise positive.
    struct PolarDisplacement
    {
      double u_r, u_theta;
    };

    Polar
    polar_stress(const double r, const double theta) const
    {
      const double P  = 0.5 * (p1 + p3);
      const double Q  = 0.5 * (p1 - p3);
      const double c  = std::cos(2. * (theta - angle));
      const double s  = std::sin(2. * (theta - angle));
      const double a2 = a * a / (r * r);
      const double a4 = a2 * a2;
      return {P * (1. - a2) + Q * (1. - 4. * a2 + 3. * a4) * c,
              P * (1. + a2) - Q * (1. + 3. * a4) * c,
              -Q * (1. + 2. * a2 - 3. * a4) * s};
    }

    PolarDisplacement
    polar_displacement(const double r, const double theta) const
    {
      const double P  = 0.5 * (p1 + p3);
      const double Q  = 0.5 * (p1 - p3);
      const double nu = poisson_ratio;
      const double c  = std::cos(2. * (theta - angle));
      const double s  = std::sin(2. * (theta - angle));
      const double f  = a * a / (2. * shear_modulus * r);
      const double a2 = a * a / (r * r);
      return {-f * (P + Q * (4. * (1. - nu) - a2) * c), f * Q * (2. * (1. - 2. * nu) + a2) * s};
    }

    /// Total Cartesian stress, continuum convention (tension positive).
    dealii::SymmetricTensor<2, 2>
    stress(const dealii::Point<2> &x) const
    {
      const double                  r  = x.norm();
      const double                  th = std::atan2(x[1], x[0]);
      const Polar                   p  = polar_stress(r, th);
      const double                  c = std::cos(th), s = std::sin(th);
      dealii::SymmetricTensor<2, 2> sigma;
      // Rotation of the polar components to x, y; sign flip to tension
      // positive.
      sigma[0][0] = -(p.sigma_r * c * c + p.sigma_theta * s * s - 2. * p.tau_rtheta * s * c);
      sigma[1][1] = -(p.sigma_r * s * s + p.sigma_theta * c * c + 2. * p.tau_rtheta * s * c);
      sigma[0][1] = -((p.sigma_r - p.sigma_theta) * s * c + p.tau_rtheta * (c * c - s * s));
      return sigma;
    }

    /// Far-field (in-situ) stress, tension positive.
    dealii::SymmetricTensor<2, 2>
    far_field_stress() const
    {
      const double                  c = std::cos(angle), s = std::sin(angle);
      dealii::SymmetricTensor<2, 2> sigma;
      sigma[0][0] = -(p1 * c * c + p3 * s * s);
      sigma[1][1] = -(p1 * s * s + p3 * c * c);
      sigma[0][1] = -(p1 - p3) * s * c;
      return sigma;
    }

    /// Cartesian displacement caused by the excavation.
    dealii::Tensor<1, 2>
    displacement(const dealii::Point<2> &x) const
    {
      const double            r  = x.norm();
      const double            th = std::atan2(x[1], x[0]);
      const PolarDisplacement u  = polar_displacement(r, th);
      const double            c = std::cos(th), s = std::sin(th);
      dealii::Tensor<1, 2>    v;
      v[0] = u.u_r * c - u.u_theta * s;
      v[1] = u.u_r * s + u.u_theta * c;
      return v;
    }
  };

  /// Polar components of a Cartesian stress at angle theta (no sign change).
  inline KirschSolution::Polar
  to_polar(const dealii::SymmetricTensor<2, 2> &sigma, const double theta)
  {
    const double c = std::cos(theta), s = std::sin(theta);
    return {sigma[0][0] * c * c + sigma[1][1] * s * s + 2. * sigma[0][1] * s * c,
            sigma[0][0] * s * s + sigma[1][1] * c * c - 2. * sigma[0][1] * s * c,
            (sigma[1][1] - sigma[0][0]) * s * c + sigma[0][1] * (c * c - s * s)};
  }
} // namespace cairn::fem
