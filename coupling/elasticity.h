#pragma once

#include <Eigen/Dense>

#include <array>
#include <cmath>

namespace cairn::coupling
{
  using Mat2 = Eigen::Matrix2d;

  /// @brief Isotropic 2D elasticity sigma = lambda tr(eps) I + 2 mu eps (tension positive).
  struct Lame
  {
    double lambda = 0, mu = 0;

    Mat2
    stress(const Mat2 &e) const
    {
      return lambda * e.trace() * Mat2::Identity() + 2 * mu * e;
    }
    /// Inverse of stress(): tr s = 2 (lambda + mu) tr e.
    Mat2
    strain(const Mat2 &s) const
    {
      const double tre = s.trace() / (2 * (lambda + mu));
      return (s - lambda * tre * Mat2::Identity()) / (2 * mu);
    }
    /// The plane-strain continuum with the same lambda and mu (REFERENCE.md 3.4).
    double
    E() const
    {
      return mu * (3 * lambda + 2 * mu) / (lambda + mu);
    }
    double
    nu() const
    {
      return lambda / (2 * (lambda + mu));
    }

    /// Secant fit of a measured (strain, stress) pair of an isotropic medium:
    /// tr s = 2 (lambda + mu) tr e, dev s = 2 mu dev e (mu least squares over the deviator).
    static Lame
    fit(const Mat2 &e, const Mat2 &s)
    {
      Lame         l;
      const Mat2   de = e - 0.5 * e.trace() * Mat2::Identity();
      const Mat2   ds = s - 0.5 * s.trace() * Mat2::Identity();
      const double dd = (de.array() * de.array()).sum();
      l.mu            = dd > 0 ? (ds.array() * de.array()).sum() / (2 * dd) : 0;
      const double lm = s.trace() / (2 * e.trace()); // lambda + mu
      if (l.mu <= 0) // isotropic strain only: lambda = mu (plane-strain nu = 1/4)
        l.mu = 0.5 * lm;
      l.lambda = lm - l.mu;
      return l;
    }

    /// The hexagonal lattice of equal discs joined by normal and shear springs kn, ks (N/m)
    /// between touching neighbours (REFERENCE.md 3.3).
    static Lame
    hexagonal_lattice(double kn, double ks)
    {
      Lame l;
      l.lambda = std::sqrt(3.0) / 4 * (kn - ks);
      l.mu     = std::sqrt(3.0) / 4 * (kn + ks);
      return l;
    }
  };

  /// In-situ stress tensor, tension positive, from the compression-positive principal stresses
  /// sigma1, sigma3 with sigma1 at angle_deg from the x axis.
  inline Mat2
  in_situ_stress(double sigma1, double sigma3, double angle_deg)
  {
    const double t = angle_deg * M_PI / 180, c = std::cos(t), s = std::sin(t);
    Mat2         q;
    q << c, -s, s, c;
    Mat2 d  = Mat2::Zero();
    d(0, 0) = -sigma1;
    d(1, 1) = -sigma3;
    return q * d * q.transpose();
  }

  /// |a - b| / |b| (Frobenius).
  inline double
  relative_error(const Mat2 &a, const Mat2 &b)
  {
    return (a - b).norm() / b.norm();
  }

  /// sigma_rr, sigma_tt, sigma_rt (compression positive) of a tension-positive tensor at theta.
  inline std::array<double, 3>
  polar_stress(const Mat2 &s, double theta)
  {
    const Eigen::Vector2d er(std::cos(theta), std::sin(theta)),
      et(-std::sin(theta), std::cos(theta));
    return {{-er.dot(s * er), -et.dot(s * et), -er.dot(s * et)}};
  }
} // namespace cairn::coupling
