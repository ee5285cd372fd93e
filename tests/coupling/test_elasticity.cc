// coupling/elasticity.h against hand-worked values: the Lame relation and its inverse, the
// secant fit, the plane-strain constants of REFERENCE.md 3.4, the lattice constants of 3.3,
// the in-situ stress tensor and its polar components. Tolerances: 1e-12 relative (a few
// roundings of O(1) operations on doubles).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/elasticity.h"

using namespace cairn::coupling;

namespace
{
  constexpr double tol = 1e-12;

  Mat2
  strain()
  {
    Mat2 e;
    e << -3e-4, 1e-4, 1e-4, -1e-4;
    return e;
  }
} // namespace

TEST(Lame, StressOfAStrainByHand)
{
  const Lame l{2e9, 3e9};
  const Mat2 s = l.stress(strain());
  // tr e = -4e-4: lambda tr e = -8e5; 2 mu e = 6e9 e.
  EXPECT_NEAR(s(0, 0), -8e5 - 1.8e6, tol * 2.6e6);
  EXPECT_NEAR(s(1, 1), -8e5 - 6e5, tol * 2.6e6);
  EXPECT_NEAR(s(0, 1), 6e5, tol * 2.6e6);
  EXPECT_NEAR(s(1, 0), 6e5, tol * 2.6e6);
}

TEST(Lame, StrainInvertsStress)
{
  const Lame l{2e9, 3e9};
  EXPECT_LT((l.strain(l.stress(strain())) - strain()).norm(), tol * strain().norm());
}

TEST(Lame, FitRecoversTheConstants)
{
  const Lame l{2e9, 3e9};
  const Lame f = Lame::fit(strain(), l.stress(strain()));
  EXPECT_NEAR(f.lambda, 2e9, tol * 3e9);
  EXPECT_NEAR(f.mu, 3e9, tol * 3e9);
}

TEST(Lame, FitOfAnIsotropicStrainTakesLambdaEqualMu)
{
  // No deviator: only lambda + mu is measured, tr s / (2 tr e); split equally.
  const Mat2 e = -1e-4 * Mat2::Identity(), s = -1e6 * Mat2::Identity();
  const Lame f = Lame::fit(e, s);
  EXPECT_NEAR(f.lambda + f.mu, 5e9, tol * 1e10); // tr s / (2 tr e) = -2e6 / -4e-4
  EXPECT_NEAR(f.lambda, f.mu, tol * 1e10);
}

TEST(Lame, PlaneStrainConstantsOfReference34)
{
  // E = mu (3 lambda + 2 mu) / (lambda + mu), nu = lambda / (2 (lambda + mu)); and they are
  // E_2D (1 + 2 nu_2D) / (1 + nu_2D)^2 and nu_2D / (1 + nu_2D) of the 2D medium,
  // E_2D = 4 mu (lambda + mu) / (lambda + 2 mu), nu_2D = lambda / (lambda + 2 mu).
  const Lame   l{2e9, 3e9};
  const double E2 = 4 * 3e9 * 5e9 / 8e9, nu2 = 2.0 / 8;
  EXPECT_NEAR(l.E(), 3e9 * 12e9 / 5e9, tol * 1e10);
  EXPECT_NEAR(l.nu(), 0.2, tol);
  EXPECT_NEAR(l.E(), E2 * (1 + 2 * nu2) / ((1 + nu2) * (1 + nu2)), tol * 1e10);
  EXPECT_NEAR(l.nu(), nu2 / (1 + nu2), tol);
}

TEST(Lame, HexagonalLatticeExampleOfReference33)
{
  // k_n = 4e10, k_s = 2e10: E_2D = 59.4 GPa (2 sqrt(3) kn (kn + ks) / (3 kn + ks)), nu_2D = 1/7.
  const Lame   l  = Lame::hexagonal_lattice(4e10, 2e10);
  const double E2 = 4 * l.mu * (l.lambda + l.mu) / (l.lambda + 2 * l.mu);
  EXPECT_NEAR(E2, 2 * std::sqrt(3.0) * 4e10 * 6e10 / 14e10, tol * 6e10);
  EXPECT_NEAR(E2, 59.4e9, 0.05e9); // the value quoted to 3 digits
  EXPECT_NEAR(l.lambda / (l.lambda + 2 * l.mu), 1.0 / 7, tol);
}

TEST(InSituStress, PrincipalAxesRotateWithTheAngle)
{
  // sigma1 = 20, sigma3 = 10 (compression positive): at 0 degrees sigma_xx = -20; at 90
  // degrees sigma_yy = -20; at 45 degrees the mean -15 on the diagonal and -(s1 - s3)/2 = -5
  // off it (q diag(-s1, -s3) q^T with c = s = 1/sqrt(2)).
  const Mat2 s0 = in_situ_stress(20, 10, 0), s90 = in_situ_stress(20, 10, 90),
             s45 = in_situ_stress(20, 10, 45);
  EXPECT_NEAR(s0(0, 0), -20, tol * 20);
  EXPECT_NEAR(s0(1, 1), -10, tol * 20);
  EXPECT_NEAR(s0(0, 1), 0, tol * 20);
  EXPECT_NEAR(s90(0, 0), -10, tol * 20);
  EXPECT_NEAR(s90(1, 1), -20, tol * 20);
  EXPECT_NEAR(s45(0, 0), -15, tol * 20);
  EXPECT_NEAR(s45(1, 1), -15, tol * 20);
  EXPECT_NEAR(s45(0, 1), -5, tol * 20);
}

TEST(PolarStress, OfTheInSituStress)
{
  // sigma1 horizontal: at theta = 90 degrees sigma_theta (along x) is sigma1, sigma_r sigma3;
  // at 45 degrees both are the mean and tau_rtheta = (s1 - s3)/2 in magnitude.
  const Mat2 s   = in_situ_stress(20, 10, 0);
  const auto p90 = polar_stress(s, M_PI / 2), p45 = polar_stress(s, M_PI / 4);
  EXPECT_NEAR(p90[0], 10, tol * 20);
  EXPECT_NEAR(p90[1], 20, tol * 20);
  EXPECT_NEAR(p90[2], 0, tol * 20);
  EXPECT_NEAR(p45[0], 15, tol * 20);
  EXPECT_NEAR(p45[1], 15, tol * 20);
  EXPECT_NEAR(std::abs(p45[2]), 5, tol * 20);
  EXPECT_NEAR(relative_error(2 * s, s), 1, tol);
}
