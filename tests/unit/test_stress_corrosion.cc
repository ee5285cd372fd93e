// Stress corrosion of parallel bonds (Potyondy 2007; dem/bond/parallel_bond.h) in the creep
// steps (dem/creep.h), through the engine: one bond between a fixed ball and a ball pulled by
// a constant force F. Its tensile stress is sigma = F/A(Rbar), A = 2 Rbar t (t = 1, no moment:
// both balls' rotations are fixed), so its radius follows
//   dRbar/dt = -beta_1 exp(beta_2 F / (2 Rbar sigma_c))   while sigma > sigma_a,
// and it breaks when sigma reaches sigma_c, at Rbar_f = F / (2 sigma_c). The reference time to
// failure is the quadrature T = int_{Rbar_f}^{Rbar_0} dR / rate(R) (composite Simpson, 4000
// intervals: relative error below 1e-12 for this smooth integrand), independent of the
// stepper. Every tolerance is stated and justified next to its check.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <memory>
#include <vector>

#include "dem/creep.h"
#include "dem/simulation.h"
#include "fixtures.h"
#include "pulled_pair.h"

using namespace cairn::dem;
using namespace cairn::dem::test;

namespace
{
  constexpr double R = 0.05, E = 1e9, sigma_c = 10e6, beta_1 = 1e-12, beta_2 = 20;
  /// sigma_0 = 0.8 sigma_c at the installed radius Rbar_0 = R: Rbar_f = 0.8 R.
  constexpr double F = 0.8 * sigma_c * 2 * R;

  double
  rate(double rbar)
  {
    return beta_1 * std::exp(beta_2 * F / (2 * rbar * sigma_c));
  }

  /// The stop wall 0.2 mm beyond the loaded ball (its bond stretched by F/Ebar = 0.8 mm).
  constexpr double x_wall = 2 * R + F / E + 2e-4;

  /// The pair bonded and in equilibrium under F (the bond carries F to 1e-10 of it).
  PulledPair
  make(double activation_stress, double fraction, double b1 = beta_1)
  {
    ParallelBondLaw bond;
    bond.modulus                     = E;
    bond.stiffness_ratio             = 2.0;
    bond.corrosion.beta_1            = b1;
    bond.corrosion.beta_2            = beta_2;
    bond.corrosion.activation_stress = activation_stress;
    return pulled_pair(bond, sigma_c, R, F, x_wall, fraction);
  }

  /// The stepper's time to failure (its creep steps' sum when the bond broke) and its count
  /// of creep steps.
  std::pair<double, long>
  time_to_failure(double fraction)
  {
    PulledPair p = make(0.0, fraction);
    const auto r = creep_to_failure(p);
    EXPECT_EQ(p.sim->diagnostics().cracks_tension, 1);
    EXPECT_EQ(p.sim->diagnostics().bonds, 0);
    return r;
  }


  const double Rf = F / (2 * sigma_c);
  /// The reference time to failure.
  double
  reference()
  {
    return simpson([](double r) { return 1 / rate(r); }, Rf, R);
  }
} // namespace

TEST(StressCorrosion, TimeToFailureUnderConstantForceConvergesAtFirstOrder)
{
  // Each creep step takes the largest step in which the bond loses the fraction alpha of its
  // radius at its present rate: Rbar_{k+1} = (1 - alpha) Rbar_k, and the time is the left
  // Riemann sum of T's integral on that geometric partition. alpha is chosen so that N steps
  // land 1e-6 below Rbar_f, (1 - alpha)^N = 0.8 (1 - 1e-6): the bond breaks after exactly N
  // steps and the error is the sum's alone (no partial last step). The left sum's error is
  // first order, err ~ sum (dR^2/2) |d(1/rate)/dR| -> (alpha/2) int R |d(1/rate)/dR| dR =: E1.
  const double T = reference();
  const double E1_a =
    0.5 * simpson([](double r) { return beta_2 * F / (2 * sigma_c * r) / rate(r); },
                  Rf,
                  R); // E1 / alpha
  std::vector<double> err;
  for (const int N : {10, 20, 40, 80, 160})
    {
      const double alpha = 1 - std::pow(0.8 * (1 - 1e-6), 1.0 / N);
      const auto [t, n]  = time_to_failure(alpha);
      EXPECT_EQ(n, N);
      const double e = (t - T) / T;
      err.push_back(e);
      // The leading error E1 is (alpha/2) beta_2 <sigma/sigma_c>, about 8.5 alpha here (T =
      // 310.6 s); the next term is O(alpha^2 beta_2^2), relative to E1 about 3 alpha
      // beta_2 / 2: the error within 10 % of E1 down to N = 10 (alpha = 0.022; measured
      // 6.6 %), within 2 % of it from N = 80 on (alpha = 0.0028; measured 0.8 %).
      EXPECT_GT(e, 0) << "N " << N; // the left sum overestimates (1/rate grows with Rbar)
      EXPECT_NEAR(e, alpha * E1_a / T, (N >= 80 ? 0.02 : 0.1) * alpha * E1_a / T)
        << "N " << N << " alpha " << alpha;
    }
  // First order: halving alpha halves the error, the ratio within 2 +- 0.1 (the second-
  // order term shifts it by the change of e/E1 between the two: measured 2.05 at N = 10 -> 20,
  // 2.01 at 80 -> 160).
  for (std::size_t k = 1; k < err.size(); ++k)
    EXPECT_NEAR(err[k - 1] / err[k], 2.0, 0.1) << k;
}

TEST(StressCorrosion, TimeToFailureWithinTheStatedErrorForAnyFraction)
{
  // Fractions that do not land on Rbar_f: the last step overshoots the failure by less than
  // one step, which adds at most alpha Rbar_f/rate(Rbar_f)/T (0.25 alpha here) to the
  // left sum's (alpha/2) beta_2 <sigma/sigma_c> (8.5 alpha): the relative error is positive and
  // below 10 alpha (the sum of both, 8.75 alpha, plus the next-order term's 7 % at
  // alpha = 0.02; measured 9.2, 9.0, 8.7, 8.7 alpha).
  const double T = reference();
  for (const double alpha : {0.02, 0.0137, 0.005, 0.001})
    {
      const auto [t, n] = time_to_failure(alpha);
      const double e    = (t - T) / T;
      EXPECT_GT(e, 0) << alpha;
      EXPECT_LT(e, 10 * alpha) << alpha << " steps " << n;
    }
}

TEST(StressCorrosion, NothingChangesBelowTheActivationStress)
{
  // sigma = 0.8 sigma_c below sigma_a = 0.85 sigma_c: the bond does not corrode, over 1e6
  // times its life at sigma_a = 0 (40 creep steps of 1e15 s). Reference: the same run
  // without corrosion (beta_1 = 0); tolerance 0 (bitwise: the radius, the bond's forces and
  // the ball's position; the equilibria's explicit steps move the ball alike in both).
  PulledPair b = make(0.85 * sigma_c, 0.01), off = make(0.85 * sigma_c, 0.01, 0.0);
  for (int k = 0; k < 40; ++k)
    {
      b.stepper->step(*b.sim);
      off.stepper->step(*off.sim);
    }
  EXPECT_GT(b.stepper->state().creep_time, 1e6 * reference());
  EXPECT_EQ(b.stepper->state().creep_time, off.stepper->state().creep_time);
  EXPECT_EQ(cracks(*b.sim), 0);
  expect_same_bond(*b.sim, *off.sim);
  expect_same_positions(*b.sim, *off.sim);
  const auto bonds = b.sim->gather_bonds();
  int        rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    {
      ASSERT_EQ(bonds.size(), 1u);
      EXPECT_EQ(bonds[0].radius, R); // lambda min(R_a, R_b), untouched
    }
}

TEST(StressCorrosion, CorrodedStateResumesBitwise)
{
  // A bond corroded halfway to failure, checkpointed and read into a new engine: the
  // radius comes back (bitwise), and the two engines step on to the same failure time and
  // ball positions (tolerance 0: the corroded radius is part of the bond's checkpointed state).
  PulledPair a = make(0.0, 0.01);
  for (int k = 0; k < 10; ++k)
    a.stepper->step(*a.sim);
  ASSERT_EQ(cracks(*a.sim), 0);
  const auto ba = a.sim->gather_bonds();
  int        rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    {
      ASSERT_EQ(ba.size(), 1u);
      EXPECT_LT(ba[0].radius, 0.95 * R); // it did corrode
    }
  PulledPair b = resumed(a, x_wall);
  expect_same_bond(*a.sim, *b.sim);
  while (cracks(*a.sim) == 0 && a.stepper->state().creep_steps < 10000)
    a.stepper->step(*a.sim);
  while (cracks(*b.sim) == 0 && b.stepper->state().creep_steps < 10000)
    b.stepper->step(*b.sim);
  EXPECT_EQ(cracks(*a.sim), 1);
  EXPECT_EQ(a.stepper->state().creep_time, b.stepper->state().creep_time);
  EXPECT_EQ(a.sim->time(), b.sim->time());
  expect_same_positions(*a.sim, *b.sim);
}
