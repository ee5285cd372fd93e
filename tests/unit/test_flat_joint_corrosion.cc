// Stress corrosion of flat joints (dem/bond/flat_joint.h: the bonded part of an element
// recedes from its tensile end) in the creep steps (dem/creep.h).
//
// The kernel's loads of a corroded element are checked against hand values; the time to
// failure through the engine against a quadrature of the corrosion ODE. One interface of
// N = 2 elements (length l = R each, lambda = 1) between a fixed ball and a ball pulled by a
// constant force F, rotations fixed (theta = 0, a uniform opening g): both elements corrode
// alike, their bonded parts l_b carry F, sigma = F / (2 l_b), so
//   dl_b/dt = -beta_1 exp(beta_2 F / (2 l_b sigma_b))   while sigma > sigma_a,
// and the elements break when sigma reaches sigma_b, at l_f = F / (2 sigma_b). The reference
// time to failure is T = int_{l_f}^{l} dl_b / rate(l_b) (composite Simpson, 4000 intervals:
// relative error below 1e-12 for this smooth integrand), independent of the stepper. Every
// tolerance is stated and justified next to its check.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "dem/bond/flat_joint.h"
#include "dem/creep.h"
#include "dem/simulation.h"
#include "fixtures.h"
#include "pulled_pair.h"

using namespace cairn::dem;
using namespace cairn::dem::test;

namespace
{
  constexpr double R = 0.05, E = 1e9, sigma_b = 10e6, beta_1 = 1e-12, beta_2 = 20;
  /// sigma_0 = 0.8 sigma_b on the whole interface (2 R): l_f = 0.8 l.
  constexpr double F = 0.8 * sigma_b * 2 * R;
  constexpr double l = R; ///< an element's length

  double
  rate(double lb)
  {
    return beta_1 * std::exp(beta_2 * F / (2 * lb * sigma_b));
  }

  const double lf = F / (2 * sigma_b);
  double
  reference()
  {
    return simpson([](double lb) { return 1 / rate(lb); }, lf, l);
  }

  /// A stiff wall 0.2 mm beyond the loaded ball's position at failure (the interface opened
  /// by F/E* = 0.8 mm, by F/(0.8 E*) = 1 mm when its bonded parts are down to l_f): it
  /// catches the ball after the interface breaks.
  constexpr double x_wall = 2 * R + F / (0.8 * E) + 2e-4;

  FlatJointLaw
  joint(double activation_stress, double b1)
  {
    FlatJointLaw fj;
    fj.modulus                     = E; // k_n = E / (2 R): the interface's k_n 2 R = E
    fj.stiffness_ratio             = 2;
    fj.elements                    = 2;
    fj.friction                    = 0.5;
    fj.corrosion.beta_1            = b1;
    fj.corrosion.beta_2            = beta_2;
    fj.corrosion.activation_stress = activation_stress;
    return fj;
  }

  /// The pair joined and in equilibrium under F.
  PulledPair
  make(double activation_stress, double fraction, double b1 = beta_1)
  {
    return pulled_pair(joint(activation_stress, b1), sigma_b, R, F, x_wall, fraction);
  }

  /// The stepper's time to failure and its creep steps.
  std::pair<double, long>
  time_to_failure(double fraction)
  {
    PulledPair p = make(0.0, fraction);
    const auto r = creep_to_failure(p);
    EXPECT_EQ(p.sim->diagnostics().cracks_tension, 2); // both elements, in tension
    EXPECT_EQ(p.sim->diagnostics().bonds, 0);
    return r;
  }


  // The kernel alone: grains of radius 0.5 m, lambda = 1 (the interface [-0.5, 0.5]), N = 2
  // elements [-0.5, 0] and [0, 0.5]; k_n = 1e9 Pa/m (E* = 1e9 Pa), k_s = 5e8 Pa/m.
  constexpr double Rk = 0.5, kn = 1e9;

  FlatJointLaw
  kernel_law()
  {
    FlatJointLaw fj;
    fj.modulus                     = kn * 2 * Rk;
    fj.stiffness_ratio             = 2;
    fj.elements                    = 2;
    fj.corrosion.beta_1            = 1e-3;
    fj.corrosion.beta_2            = 10;
    fj.corrosion.activation_stress = 0;
    return fj;
  }

  FlatJointLaw::State
  kernel_state(const FlatJointLaw &fj, double strength)
  {
    BondStrengths s;
    s.tensile_mean = strength;
    s.shear_mean   = 1e12;
    Random rng(1);
    return fj.install(rng, s, BondedPair{});
  }

  /// One step to overlap u (theta increment dtheta) of the kernel; the cracks it reports.
  std::vector<BondBreak>
  kernel_step(const FlatJointLaw &fj, FlatJointLaw::State &st, double u, double dtheta)
  {
    std::vector<BondBreak> out;
    fj.step(fj.section(Rk, Rk),
            BondMotion{Rk, Rk, u, u - st.delta, 0, dtheta},
            st,
            [&](const BondBreak &b) { out.push_back(b); });
    return out;
  }
} // namespace

TEST(FlatJointCorrosion, CorrodedElementCarriesItsBondedPartAndCompressionOnly)
{
  // Hand values (exact in real arithmetic; 1e-12 of the load's scale is round-off with a wide
  // margin). Opening u = 1e-5 m uniform (theta = 0): sigma = 1e4 Pa. corrode() over dt with
  // rate beta_1 exp(beta_2 sigma/sigma_b), sigma_b = 1e5: rate = 1e-3 e^1 m/s; dt chosen so
  // that each element loses half its length (0.25 m): dt = 0.25 / rate.
  const FlatJointLaw fj  = kernel_law();
  const auto         sec = fj.section(Rk, Rk);
  auto               st  = kernel_state(fj, 1e5);
  EXPECT_TRUE(kernel_step(fj, st, -1e-5, 0).empty());
  EXPECT_NEAR(st.fn, -kn * 1e-5 * 1.0, 1e-12 * 1e4);
  EXPECT_NEAR(fj.corrosion_rate(sec, st, 0), 1e-3 * std::exp(1.0), 1e-15);
  EXPECT_EQ(fj.corroding(sec, st), 2);
  // The step that loses 0.2 of an element's length: fraction 0.2 of l = 0.5 m at the rate.
  EXPECT_NEAR(fj.corrosion_step(sec, st, 0.2), 0.2 * 0.5 / (1e-3 * std::exp(1.0)), 1e-12);
  const double          dt = 0.25 / (1e-3 * std::exp(1.0));
  FlatJointLaw::Section s2 = sec;
  EXPECT_NEAR(fj.corrode(Rk, Rk, dt, s2, st), 0.5, 1e-12);
  // Equal closings: the fronts start at each element's end x_e - l/2; the bonded parts are
  // [-0.25, 0] and [0.25, 0.5].
  EXPECT_EQ(st.element[0].tip, -1);
  EXPECT_EQ(st.element[1].tip, -1);
  EXPECT_NEAR(st.element[0].corroded, 0.5, 1e-12);
  // The same opening: F = -k_n u (0.25 + 0.25) = -5e3 N; M = -k_n int x g dx over the bonded
  // parts = k_n u (x^2/2 from -0.25 to 0 + from 0.25 to 0.5) = 1e4 (-0.03125 + 0.09375) =
  // 625 N m.
  EXPECT_TRUE(kernel_step(fj, st, -1e-5, 0).empty());
  EXPECT_NEAR(st.fn, -5e3, 1e-12 * 1e4);
  EXPECT_NEAR(st.m, 625, 1e-12 * 1e4);
  // Closed by u = 1e-5 m: the debonded parts carry compression as well, the whole interface
  // F = k_n u 1 m = 1e4 N, M = 0.
  EXPECT_TRUE(kernel_step(fj, st, 1e-5, 0).empty());
  EXPECT_NEAR(st.fn, 1e4, 1e-12 * 1e4);
  EXPECT_NEAR(st.m, 0, 1e-12 * 1e4);
  // Under compression nothing corrodes.
  EXPECT_EQ(fj.corroding(sec, st), 0);
  const auto before = st;
  fj.corrode(Rk, Rk, 1e9, s2, st);
  EXPECT_EQ(std::memcmp(&before, &st, sizeof st), 0);
  // Open again to sigma = 0.95 sigma_b (below it: no break, u = 0.95e-4); then a corrosion
  // step that eats the rest (c = 1): the elements break in tension in the next step, two
  // cracks at the elements' centres, as long as the elements.
  EXPECT_TRUE(kernel_step(fj, st, -0.95e-4, 0).empty());
  fj.corrode(Rk, Rk, 1e9, s2, st);
  EXPECT_EQ(st.element[0].corroded, 1.0);
  EXPECT_EQ(st.element[1].corroded, 1.0);
  EXPECT_EQ(fj.corroding(sec, st), 0);
  const auto broken = kernel_step(fj, st, -0.95e-4, 0);
  ASSERT_EQ(broken.size(), 2u);
  EXPECT_EQ(broken[0].mode, BondFailure::tension);
  EXPECT_DOUBLE_EQ(broken[0].offset, -0.25);
  EXPECT_DOUBLE_EQ(broken[1].offset, 0.25);
  EXPECT_DOUBLE_EQ(broken[0].length, 0.5);
  EXPECT_EQ(st.bonded_elements(2), 0);
}

TEST(FlatJointCorrosion, FrontStartsAtTheTensileEnd)
{
  // A rotation theta = 1e-5 rad at zero overlap: g(x) = theta x, element 0 ([-0.5, 0]) in
  // tension at x = -0.5 (sigma = k_n theta 0.5 = 5e3 Pa), element 1 in compression. Only
  // element 0 corrodes, from x = -0.5: after losing half its length its bonded part is
  // [-0.25, 0], largest tension k_n theta 0.25 = 2.5e3 Pa there; element 1 is untouched.
  const FlatJointLaw fj  = kernel_law();
  auto               sec = fj.section(Rk, Rk);
  auto               st  = kernel_state(fj, 1e5);
  EXPECT_TRUE(kernel_step(fj, st, 0, 1e-5).empty());
  EXPECT_EQ(fj.corroding(sec, st), 1);
  const double rate = fj.corrosion_rate(sec, st, 0);
  EXPECT_NEAR(rate, 1e-3 * std::exp(10 * 5e3 / 1e5), 1e-15);
  EXPECT_EQ(fj.corrosion_rate(sec, st, 1), 0.0);
  fj.corrode(Rk, Rk, 0.25 / rate, sec, st);
  EXPECT_EQ(st.element[0].tip, -1);
  EXPECT_NEAR(st.element[0].corroded, 0.5, 1e-12);
  EXPECT_EQ(st.element[1].tip, 0);
  EXPECT_EQ(st.element[1].corroded, 0.0);
  EXPECT_NEAR(fj.corrosion_rate(sec, st, 0), 1e-3 * std::exp(10 * 2.5e3 / 1e5), 1e-15);
  // Turned the other way (theta = -1e-5): element 0's bonded part [-0.25, 0] is in
  // compression and does not corrode; element 1 now is in tension at x = 0.5 and its front
  // starts there (+1).
  kernel_step(fj, st, 0, -2e-5);
  EXPECT_EQ(fj.corrosion_rate(sec, st, 0), 0.0);
  fj.corrode(Rk, Rk, 1.0, sec, st);
  EXPECT_EQ(st.element[1].tip, 1);
  EXPECT_GT(st.element[1].corroded, 0.0);
}

TEST(FlatJointCorrosion, TimeToFailureUnderConstantForceConvergesAtFirstOrder)
{
  // Each creep step takes the largest step in which an element's bonded part loses alpha l
  // at its present rate: l_b,k = l (1 - k alpha), and the time is the Riemann sum of T's
  // integral on that uniform partition at each interval's upper end (the rate at the start
  // of the step). alpha is chosen so that N steps land 1e-6 below l_f, N alpha = 1 - 0.8
  // (1 - 1e-6): the elements break after exactly N steps and the error is the sum's alone.
  // Its leading term is (h/2) (1/rate(l) - 1/rate(l_f)) =: alpha E1, h = alpha l (the
  // Euler-Maclaurin formula of the upper sum).
  const double        T    = reference();
  const double        E1_a = 0.5 * l * (1 / rate(l) - 1 / rate(lf)); // E1 / alpha
  std::vector<double> err;
  for (const int N : {10, 20, 40, 80, 160})
    {
      const double alpha = (1 - 0.8 * (1 - 1e-6)) / N;
      const auto [t, n]  = time_to_failure(alpha);
      EXPECT_EQ(n, N);
      const double e = (t - T) / T;
      err.push_back(e);
      // The next term of the error is (h^2/12) (f'(l) - f'(l_f)), f = 1/rate, relative to
      // the leading one about alpha beta_2 / 6 l (1/f df/dl ~ beta_2 sigma/sigma_b / l_b): 7 %
      // at N = 10 (alpha = 0.02; a 10 % tolerance), 0.8 % at N = 80 (2 %). Measured (T =
      // 310.6 s; e about 9 alpha): e over the leading term 1.053, 1.026, 1.013, 1.007, 1.003
      // at N = 10 to 160.
      EXPECT_GT(e, 0) << "N " << N; // the upper sum overestimates (1/rate grows with l_b)
      EXPECT_NEAR(e, alpha * E1_a / T, (N >= 80 ? 0.02 : 0.1) * alpha * E1_a / T)
        << "N " << N << " alpha " << alpha;
    }
  // First order: halving alpha halves the error, the ratio within 2 +- 0.1 (the second-order
  // term shifts it by the change of e/E1 between the two, at most 4 % at N = 10 -> 20;
  // measured 2.051, 2.026, 2.013, 2.007).
  for (std::size_t k = 1; k < err.size(); ++k)
    EXPECT_NEAR(err[k - 1] / err[k], 2.0, 0.1) << k;
}

TEST(FlatJointCorrosion, NothingChangesBelowTheActivationStress)
{
  // sigma = 0.8 sigma_b below sigma_a = 0.85 sigma_b: nothing corrodes over 1e6 times the
  // life at sigma_a = 0 (40 creep steps of 1e15 s). Reference: the same run without
  // corrosion (beta_1 = 0); tolerance 0 (bitwise: the interface's forces and half length,
  // the ball's position, the time).
  PulledPair b = make(0.85 * sigma_b, 0.01), off = make(0.85 * sigma_b, 0.01, 0.0);
  EXPECT_EQ(b.sim->corroding_bonds(), 0);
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
}

TEST(FlatJointCorrosion, CorrodedStateResumesBitwise)
{
  // An interface corroded halfway to failure (10 of the 20 or 21 steps at alpha = 0.01),
  // checkpointed and read into a new engine: both step on to the same failure (creep steps,
  // time, ball positions; tolerance 0: the elements' corroded fractions and fronts are part of
  // the checkpointed state, and a resumed run that lost them would fail 10 steps later).
  PulledPair a = make(0.0, 0.01);
  for (int k = 0; k < 10; ++k)
    a.stepper->step(*a.sim);
  ASSERT_EQ(cracks(*a.sim), 0);
  EXPECT_EQ(a.sim->corroding_bonds(), 2);
  PulledPair b = resumed(a, x_wall);
  while (cracks(*a.sim) == 0 && a.stepper->state().creep_steps < 10000)
    a.stepper->step(*a.sim);
  while (cracks(*b.sim) == 0 && b.stepper->state().creep_steps < 10000)
    b.stepper->step(*b.sim);
  EXPECT_EQ(cracks(*a.sim), 2);
  EXPECT_LE(a.stepper->state().creep_steps, 21u); // 0.2 of l at 0.01 per step
  EXPECT_EQ(a.stepper->state().creep_steps, b.stepper->state().creep_steps);
  EXPECT_EQ(a.stepper->state().creep_time, b.stepper->state().creep_time);
  EXPECT_EQ(a.sim->time(), b.sim->time());
  expect_same_positions(*a.sim, *b.sim);
}
