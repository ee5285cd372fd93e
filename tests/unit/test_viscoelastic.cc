// Unit tests of the generalized Kelvin and Burgers contact laws against the closed forms of
// REFERENCE.md 2.2 (and an independent Eigen matrix exponential for Burgers relaxation).
// Every tolerance is stated and justified next to its check.

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "dem/contact/viscoelastic.h"

using namespace cairn::dem;

namespace
{
  constexpr auto   trap = ViscoelasticIntegrator::trapezoidal;
  constexpr auto   expo = ViscoelasticIntegrator::exponential;
  constexpr double kInf = std::numeric_limits<double>::infinity();

  /// Relaxation of the generalized Kelvin chain, REFERENCE.md 2.2.
  double
  kelvin_relaxation(double km, double kk, double ck, double u0, double t)
  {
    return u0 * (km * kk / (km + kk) + km * km / (km + kk) * std::exp(-t * (km + kk) / ck));
  }

  /// Creep of the Burgers chain (cm = inf: generalized Kelvin), REFERENCE.md 2.2.
  double
  creep(double km, double kk, double ck, double cm, double f0, double t)
  {
    return f0 / km + f0 / kk * (1.0 - std::exp(-kk * t / ck)) +
           (std::isinf(cm) ? 0.0 : f0 * t / cm);
  }

  struct RelaxationError
  {
    double normal = 0.0, shear = 0.0;
  };

  /// Imposes overlap u0 and shear displacement us0 at t = 0 (fresh contact), holds them for
  /// [0, T], and returns the max relative error of f_n and f_s against the closed form.
  template <class Law>
  RelaxationError
  relax_kelvin(const Law              &law,
               const KelvinParameters &n,
               const KelvinParameters &s,
               double                  u0,
               double                  us0,
               double                  dt,
               double                  T)
  {
    typename Law::State st;
    RelaxationError     e;
    const int           steps = static_cast<int>(std::lround(T / dt));
    for (int i = 0; i <= steps; ++i)
      {
        const double t  = i * dt;
        const auto   f  = law.compute({u0, 0.0, i == 0 ? us0 : 0.0, dt}, st);
        const double fn = kelvin_relaxation(n.km, n.kk, n.ck, u0, t);
        const double fs = -kelvin_relaxation(s.km, s.kk, s.ck, us0, t); // f_s opposes u_s
        e.normal        = std::max(e.normal, std::abs(f.fn - fn) / std::abs(fn));
        e.shear         = std::max(e.shear, std::abs(f.fs - fs) / std::abs(fs));
      }
    return e;
  }

  const KelvinParameters seed{1e7, 1e7, 1e7}; // Table 1 of the seed, C_k fixed by exp(-2t)
  constexpr double       seed_u0 = 0.05;      // m, the seed's overlap
  constexpr double       seed_dt = 1e-3;      // s, the default step (dt/tau = 2e-3)
} // namespace

// ---------------------------------------------------------------- the seed's relaxation test
TEST(Viscoelastic, SeedRelaxationClosedForm)
{
  // f = 2.5e5 (1 + exp(-2t)) N: the two forms of REFERENCE.md 2.2 agree (round-off only).
  for (double t : {0.0, 0.3, 1.0, 5.0})
    EXPECT_NEAR(kelvin_relaxation(1e7, 1e7, 1e7, 0.05, t), 2.5e5 * (1 + std::exp(-2 * t)), 1e-9);
}

TEST(Viscoelastic, SeedRelaxationNormalAndShear)
{
  // mu = 10 keeps the shear cap out of the way (|f_s| <= 5e5 < 10 * 2.5e5).
  for (auto integ : {trap, expo})
    {
      const KelvinLaw law(seed, seed, 10.0, integ, seed_dt);
      const auto      e = relax_kelvin(law, seed, seed, seed_u0, 0.02, seed_dt, 5.0);
      if (integ == trap)
        {
          // Crank-Nicolson phase error per step (lambda dt)^3/12, lambda dt = 2e-3, over 5000
          // steps: ~3e-6 of the fast mode; 1e-3 is the acceptance bound.
          EXPECT_LT(e.normal, 1e-3);
          EXPECT_LT(e.shear, 1e-3);
          EXPECT_LT(e.normal, 1e-5); // what the estimate above predicts, with margin
        }
      else
        {
          // exact update: only round-off, ~n eps in E^n with n = 5000 -> ~1e-12 worst case.
          EXPECT_LT(e.normal, 1e-12);
          EXPECT_LT(e.shear, 1e-12);
        }
    }
}

TEST(Viscoelastic, FreshContactIsInstantaneousElastic)
{
  // t = 0 of the analytic solution: F = K_m u0, Kelvin unit unstrained (exact arithmetic).
  const KelvinLaw  law({2e7, 3e8, 1e6}, {5e6, 1e7, 1e5}, 0.5, expo, seed_dt);
  KelvinLaw::State st;
  const auto       f = law.compute({0.01, 0.0, 1e-3, seed_dt}, st);
  EXPECT_DOUBLE_EQ(f.fn, 2e7 * 0.01);
  EXPECT_DOUBLE_EQ(f.fs, -5e6 * 1e-3);
  EXPECT_EQ(st.normal.uk, 0.0);
  EXPECT_EQ(st.shear.uk, 0.0);
  EXPECT_DOUBLE_EQ(law.normal_stiffness(), 2e7); // critical step uses K_m (REFERENCE 2.4)
  EXPECT_DOUBLE_EQ(law.shear_stiffness(), 5e6);
}

TEST(Viscoelastic, RelaxationAnyStiffnessRatio)
{
  // K_k/K_m from 1e-3 to 1e3, dt = tau/100: trapezoidal error ~ 5 tau/dt (dt/tau)^3/12 = 4e-5
  // of the fast mode, bounded by 1e-3 (acceptance); exponential exact (round-off, 500 steps).
  for (double ratio : {1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3})
    for (double ck : {1e5, 1e7})
      {
        const KelvinParameters p{1e7, ratio * 1e7, ck};
        const double           tau = ck / (p.km + p.kk), dt = tau / 100;
        for (auto integ : {trap, expo})
          {
            const KelvinLaw law(p, p, 10.0, integ, dt);
            const auto      e   = relax_kelvin(law, p, p, 0.01, 0.003, dt, 5 * tau);
            const double    tol = integ == trap ? 1e-3 : 1e-12;
            EXPECT_LT(e.normal, tol) << "ratio " << ratio << " ck " << ck;
            EXPECT_LT(e.shear, tol) << "ratio " << ratio << " ck " << ck;
          }
      }
}

TEST(Viscoelastic, RelaxationWithoutPrecomputedStep)
{
  // compute() with a dt other than the precomputed one recomputes the coefficients: same result
  // (bit for bit: same arithmetic).
  const KelvinLaw  a(seed, seed, 10.0, expo, seed_dt), b(seed, seed, 10.0, expo);
  KelvinLaw::State sa, sb;
  for (int i = 0; i < 100; ++i)
    {
      const ContactKinematics k{seed_u0, 0.0, i == 0 ? 0.01 : 0.0, seed_dt};
      const auto              fa = a.compute(k, sa), fb = b.compute(k, sb);
      EXPECT_EQ(fa.fn, fb.fn);
      EXPECT_EQ(fa.fs, fb.fs);
    }
}

// ---------------------------------------------------------------- creep
namespace
{
  /// Force-controlled normal creep through compute(): each step the overlap is chosen so that
  /// f_n = F0 (f_n is affine in the overlap while the chain is attached, so two trial
  /// evaluations find it exactly). Returns the max relative error of the overlap.
  template <class Law>
  double
  creep_through_compute(const Law &law, double f0, double cm, double dt, double T)
  {
    const auto         &n = law.normal;
    typename Law::State st;
    double              u = f0 / n.km;
    law.compute({u, 0.0, 0.0, dt}, st); // fresh: f = K_m u0 = F0
    double    err   = 0.0;
    const int steps = static_cast<int>(std::lround(T / dt));
    for (int i = 1; i <= steps; ++i)
      {
        auto         sa = st, sb = st;
        const double fa = law.compute({u, 0.0, 0.0, dt}, sa).fn;
        const double fb = law.compute({u * 1.001, 0.0, 0.0, dt}, sb).fn;
        u += (f0 - fa) / ((fb - fa) / (u * 0.001));
        const double fn = law.compute({u, 0.0, 0.0, dt}, st).fn;
        EXPECT_NEAR(fn, f0, 1e-9 * f0); // the affine solve is exact up to round-off
        const double ref = creep(n.km, n.kk, n.ck, cm, f0, i * dt);
        err              = std::max(err, std::abs(u - ref) / ref);
      }
    return err;
  }
} // namespace

TEST(Viscoelastic, CreepKelvin)
{
  // Seed constants, F0 = 1e5 N, creep time C_k/K_k = 1 s, 5 s. Both integrators interpolate the
  // displacement linearly in a step, so neither is exact for creep: second order, error
  // O((dt/tau)^2) = O(1e-6) at the default step, measured 1.9e-8 for both; tolerance 1e-6
  // (the acceptance bound is 1e-3).
  for (auto integ : {trap, expo})
    {
      const KelvinLaw law(seed, seed, 0.5, integ, seed_dt);
      EXPECT_LT(creep_through_compute(law, 1e5, kInf, seed_dt, 5.0), 1e-6);
    }
}

TEST(Viscoelastic, CreepBurgers)
{
  // Burgers creep adds F0 t/C_m (REFERENCE.md 2.2). C_m = 1e8 N s/m: 5 s add 5e-3 m to 0.02 m.
  const BurgersParameters p{1e7, 1e7, 1e7, 1e8};
  for (auto integ : {trap, expo})
    {
      const BurgersLaw law(p, p, 0.5, integ, seed_dt);
      // as CreepKelvin (measured 1.8e-8 trapezoidal, 2.1e-8 exponential)
      EXPECT_LT(creep_through_compute(law, 1e5, p.cm, seed_dt, 5.0), 1e-6);
    }
}

TEST(Viscoelastic, CreepUnderPrescribedForceIsExact)
{
  // The prescribed-force step (used by the cap and the clamp) is exact for a constant force with
  // the exponential integrator: round-off only (1e-12 over 5000 steps).
  for (double cm : {kInf, 1e8})
    {
      const auto unit = std::isinf(cm) ? ViscoelasticUnit::kelvin(1e7, 1e7, 1e7) :
                                         ViscoelasticUnit::burgers(1e7, 1e7, 1e7, cm);
      const auto c    = unit.step(seed_dt, expo);
      auto       s    = ViscoelasticUnit::instantaneous(1e5);
      double     err  = 0.0;
      for (int i = 1; i <= 5000; ++i)
        {
          unit.advance_force(1e5, c, s);
          const double u   = s.uk + s.uc + s.f / unit.km;
          const double ref = creep(1e7, 1e7, 1e7, cm, 1e5, i * seed_dt);
          err              = std::max(err, std::abs(u - ref) / ref);
        }
      EXPECT_LT(err, 1e-12);
    }
}

TEST(Viscoelastic, PrescribedForceRampIsExact)
{
  // Force ramp f = R t on an unloaded chain (the force-driven step assumes f linear in a step):
  // C_k u_k' + K_k u_k = R t  =>  u_k = (R/K_k) [t - (C_k/K_k)(1 - exp(-K_k t/C_k))],
  // C_m u_c' = R t  =>  u_c = R t^2/(2 C_m). Exponential: exact (round-off, 1e-12 of the final
  // u_k); trapezoidal: second order, K_k dt/C_k = 1e-2, measured ~1e-6, tolerance 1e-5.
  const double kk = 1e7, ck = 1e7, cm = 1e8, rate = 1e5, dt = 1e-2;
  const auto   unit = ViscoelasticUnit::burgers(1e7, kk, ck, cm);
  for (auto integ : {trap, expo})
    {
      const auto              c = unit.step(dt, integ);
      ViscoelasticUnit::State s;
      const double            scale = rate / kk * 5.0;
      for (int i = 1; i <= 500; ++i)
        {
          const double t = i * dt;
          unit.advance_force(rate * t, c, s);
          const double uk  = rate / kk * (t - ck / kk * (1 - std::exp(-kk * t / ck)));
          const double tol = integ == expo ? 1e-12 : 1e-5;
          EXPECT_NEAR(s.uk, uk, tol * scale) << i;
          EXPECT_NEAR(s.uc, rate * t * t / (2 * cm), 1e-12 * rate * 25 / (2 * cm)) << i; // exact
          EXPECT_DOUBLE_EQ(s.f, rate * t);
        }
    }
}

// ---------------------------------------------------------------- Burgers relaxation
TEST(Viscoelastic, BurgersRelaxationAgainstEigen)
{
  // Reference independent of the law's Sylvester formula: y = (u_k, u_c - u) obeys y' = -M y for
  // a held overlap, y(0) = (0, -u0), f = -K_m (y_1 + y_2); exp(-M t) from Eigen's eigensolver.
  // Exponential: round-off (1e-11: the eigenvector basis of M costs a digit); trapezoidal at
  // dt/tau = 2e-3: 1e-3 acceptance (second order, ~1e-6 expected).
  const double    km = 1e7, kk = 3e7, ck = 1e7, cm = 5e7, u0 = 0.05;
  Eigen::Matrix2d M;
  M << (km + kk) / ck, km / ck, km / cm, km / cm;
  Eigen::EigenSolver<Eigen::Matrix2d> es(M);
  const Eigen::Matrix2d               V = es.eigenvectors().real(), Vi = V.inverse();
  const Eigen::Vector2d               l   = es.eigenvalues().real(), y0(0.0, -u0);
  const double                        tau = ck / (km + kk), dt = tau / 500;

  for (auto integ : {trap, expo})
    {
      const BurgersLaw  law({km, kk, ck, cm}, {km, kk, ck, cm}, 10.0, integ, dt);
      BurgersLaw::State st;
      double            err = 0.0;
      for (int i = 0; i <= 5000; ++i) // 10 tau, beyond which f has decayed by the slow mode
        {
          const double          t = i * dt;
          const auto            f = law.compute({u0, 0.0, 0.0, dt}, st);
          const Eigen::Vector2d e(std::exp(-l(0) * t), std::exp(-l(1) * t));
          const Eigen::Vector2d y   = V * e.asDiagonal() * Vi * y0;
          const double          ref = -km * (y(0) + y(1));
          err                       = std::max(err, std::abs(f.fn - ref) / ref);
        }
      EXPECT_LT(err, integ == trap ? 1e-3 : 1e-11) << static_cast<int>(integ);
    }
}

TEST(Viscoelastic, BurgersWithHugeCmIsKelvin)
{
  // C_m = 1e30: the dashpot adds dt f/C_m ~ 1e-28 m per step; forces agree to 1e-12 relative.
  for (auto integ : {trap, expo})
    {
      const KelvinLaw   k({1e7, 2e8, 1e6}, seed, 10.0, integ, seed_dt);
      const BurgersLaw  b({1e7, 2e8, 1e6, 1e30}, {1e7, 1e7, 1e7, 1e30}, 10.0, integ, seed_dt);
      KelvinLaw::State  sk;
      BurgersLaw::State sb;
      for (int i = 0; i < 2000; ++i)
        {
          const ContactKinematics kin{0.01 + 1e-6 * i, 0.0, 1e-5, seed_dt};
          const auto              fk = k.compute(kin, sk), fb = b.compute(kin, sb);
          EXPECT_NEAR(fb.fn, fk.fn, 1e-12 * fk.fn);
          EXPECT_NEAR(fb.fs, fk.fs, 1e-12 * std::abs(fk.fs));
        }
    }
}

// ---------------------------------------------------------------- limits
TEST(Viscoelastic, LimitDashpotToZeroIsSpringsInSeries)
{
  // C_k = 1e-6 (tau = 5e-14 s, dt/tau = 2e10): the Kelvin unit is a bare spring, the chain is
  // K_m K_k/(K_m+K_k) = 5e6 N/m after the first step.
  const KelvinParameters p{1e7, 1e7, 1e-6};
  const double           series = 5e6 * seed_u0;
  {
    const KelvinLaw  law(p, p, 10.0, expo, seed_dt);
    KelvinLaw::State st;
    EXPECT_DOUBLE_EQ(law.compute({seed_u0, 0.0, 0.0, seed_dt}, st).fn, 1e7 * seed_u0); // t = 0
    for (int i = 1; i < 100; ++i)
      {
        // E = exp(-2e10) = 0: the exact update lands on the relaxed state (round-off, 1e-12)
        const double u = seed_u0 * (1 + 0.01 * i); // also along a ramp: f = K_series u
        EXPECT_NEAR(law.compute({u, 0.0, 0.0, seed_dt}, st).fn, 5e6 * u, 1e-12 * 5e6 * u);
      }
  }
  {
    // Trapezoidal: not L-stable. The fast mode is multiplied by (1 - z/2)/(1 + z/2) = -1 + 2e-10
    // per step (z = 2e10): the force flips around the series value each step and never decays
    // visibly, bounded by the instantaneous K_m u0; the mean of two steps is the series value
    // to ~1e-10 (tolerance 1e-8).
    const KelvinLaw  law(p, p, 10.0, trap, seed_dt);
    KelvinLaw::State st;
    double           prev = law.compute({seed_u0, 0.0, 0.0, seed_dt}, st).fn;
    for (int i = 1; i < 100; ++i)
      {
        const double f = law.compute({seed_u0, 0.0, 0.0, seed_dt}, st).fn;
        EXPECT_LE(std::abs(f - series), std::abs(1e7 * seed_u0 - series) * (1 + 1e-12));
        EXPECT_LT((f - series) * (prev - series), 0.0); // sign flip
        EXPECT_NEAR(0.5 * (f + prev), series, 1e-8 * series);
        prev = f;
      }
  }
}

TEST(Viscoelastic, LimitDashpotToInfinityIsKmAlone)
{
  // C_k = 1e20: tau = 5e12 s; over 1 s the Kelvin unit moves by ~t/tau = 2e-13 of the overlap:
  // f = K_m u to 1e-11 relative, normal (ramp up) and shear (incremental ramp), both integrators.
  const KelvinParameters p{1e7, 1e7, 1e20};
  for (auto integ : {trap, expo})
    {
      const KelvinLaw  law(p, p, 10.0, integ, seed_dt);
      KelvinLaw::State st;
      for (int i = 0; i <= 1000; ++i)
        {
          const double u = 0.01 + 1e-5 * i, us = 1e-6 * (i + 1);
          const auto   f = law.compute({u, 1e-2, 1e-6, seed_dt}, st);
          EXPECT_NEAR(f.fn, 1e7 * u, 1e-11 * 1e7 * u);
          EXPECT_NEAR(f.fs, -1e7 * us, 1e-11 * 1e7 * us);
        }
    }
}

// ---------------------------------------------------------------- dt >> tau
TEST(Viscoelastic, LargeStepExponentialMonotoneAndExact)
{
  // dt = 100 tau: the exact update is the closed form at every step (round-off, 1e-12), so it
  // decreases monotonically from K_m u0 to the relaxed force and never leaves that interval.
  const double     tau = 0.5, dt = 100 * tau;
  const KelvinLaw  law(seed, seed, 10.0, expo, dt);
  KelvinLaw::State st;
  double           prev = kInf;
  for (int i = 0; i < 50; ++i)
    {
      const double f = law.compute({seed_u0, 0.0, 0.0, dt}, st).fn;
      EXPECT_LE(f, prev);
      EXPECT_GE(f, 2.5e5 * (1 - 1e-12));
      EXPECT_LE(f, 5e5 * (1 + 1e-12));
      EXPECT_NEAR(f, kelvin_relaxation(1e7, 1e7, 1e7, seed_u0, i * dt), 1e-12 * 2.5e5);
      prev = f;
    }
}

TEST(Viscoelastic, LargeStepBurgersExponentialMonotone)
{
  // Burgers relaxes to zero force (C_m flows). The exact update decreases monotonically and stays
  // in [0, K_m u0] for dt/tau from 1e-3 to 1e10 (round-off slack 1e-14 relative).
  const BurgersParameters p{1e7, 1e7, 1e7, 1e8};
  for (double r : {1e-3, 1.0, 100.0, 1e10})
    {
      const double      dt = r * 0.5;
      const BurgersLaw  law(p, p, 10.0, expo, dt);
      BurgersLaw::State st;
      double            prev = kInf;
      for (int i = 0; i < 50; ++i)
        {
          const double f = law.compute({seed_u0, 0.0, 0.0, dt}, st).fn;
          EXPECT_LE(f, prev * (1 + 1e-14) + 1e-300) << r;
          EXPECT_GE(f, 0.0);
          EXPECT_LE(f, 1e7 * seed_u0 * (1 + 1e-14));
          prev = f;
        }
      if (r >= 100.0)
        {
          EXPECT_LT(prev, 1e-12 * 1e7 * seed_u0); // fully relaxed (exp(-50 dt/tau_slow) = 0)
        }
    }
}

TEST(Viscoelastic, LargeStepTrapezoidalBoundedNeverGrows)
{
  // dt = 100 tau: Crank-Nicolson multiplies the deviation from the relaxed force by
  // R = (1 - z/2)/(1 + z/2), z = dt/tau = 100: R = -49/51 = -0.961. It flips sign every step and
  // decays slowly (A-stable, not L-stable); |deviation| never grows and stays below the initial
  // one. Checked: sign flip, dev_{n+1}/dev_n = -49/51 (1e-9), bounded by the initial value.
  const double     tau = 0.5, dt = 100 * tau, relaxed = 2.5e5;
  const KelvinLaw  law(seed, seed, 10.0, trap, dt);
  KelvinLaw::State st;
  double           dev  = law.compute({seed_u0, 0.0, 0.0, dt}, st).fn - relaxed;
  const double     dev0 = dev;
  for (int i = 1; i < 200; ++i)
    {
      const double d = law.compute({seed_u0, 0.0, 0.0, dt}, st).fn - relaxed;
      EXPECT_LE(std::abs(d), std::abs(dev) * (1 + 1e-12));
      EXPECT_LE(std::abs(d), std::abs(dev0));
      if (std::abs(dev) > 1e-6 * relaxed) // flips until it has decayed to round-off
        {
          EXPECT_LT(d * dev, 0.0);
          EXPECT_NEAR(d / dev, -49.0 / 51.0, 1e-9);
        }
      dev = d;
    }
}

// ---------------------------------------------------------------- convergence
TEST(Viscoelastic, TrapezoidalSecondOrder)
{
  // Max error over 5 tau at dt/tau = 0.2, 0.1, 0.05, 0.025: ratios ~4 on halving dt (measured;
  // accepted 3.7-4.3, the leading-order error dominates at these steps). Kelvin and Burgers.
  const KelvinParameters  kp{1e7, 3e7, 1e7};
  const BurgersParameters bp{1e7, 3e7, 1e7, 1e7};
  const double            tau          = 0.25;
  auto                    kelvin_error = [&](double dt) {
    const KelvinLaw law(kp, kp, 10.0, trap, dt);
    return relax_kelvin(law, kp, kp, 0.01, 0.001, dt, 5 * tau).normal;
  };
  auto burgers_error = [&](double dt) { // against the exact (exponential) update at the same times
    const BurgersLaw  a(bp, bp, 10.0, trap, dt), b(bp, bp, 10.0, expo, dt);
    BurgersLaw::State sa, sb;
    double            err = 0.0;
    for (int i = 0; i <= std::lround(5 * tau / dt); ++i)
      {
        const double fa = a.compute({0.01, 0.0, 0.0, dt}, sa).fn;
        const double fb = b.compute({0.01, 0.0, 0.0, dt}, sb).fn;
        err             = std::max(err, std::abs(fa - fb) / fb);
      }
    return err;
  };
  using Error = std::function<double(double)>;
  for (const Error &error : {Error(kelvin_error), Error(burgers_error)})
    {
      double prev = error(0.2 * tau);
      for (double r : {0.1, 0.05, 0.025})
        {
          const double e = error(r * tau);
          EXPECT_GT(prev / e, 3.7) << "dt/tau " << r;
          EXPECT_LT(prev / e, 4.3) << "dt/tau " << r;
          prev = e;
        }
    }
}

// ---------------------------------------------------------------- slip
TEST(Viscoelastic, CyclicShearThroughSlipAndBack)
{
  // Normal chain with C_k = 1e20: f_n = K_m u_n constant (to 1e-13), cap = mu f_n = 5e4 N.
  // Shear chain: K_m = K_k = 1e7, C_k = 1e6 (tau = 0.05 s, creep time 0.1 s). Shear displacement
  // cycles +-0.02 m (elastic force 2e5 N, 4x the cap) at 0.1 m/s, dt = 1e-4 s.
  const KelvinParameters n{1e7, 1e7, 1e20}, s{1e7, 1e7, 1e6};
  const double           mu = 0.5, un = 0.01, cap = mu * 1e7 * un, dt = 1e-4, v = 0.1;
  for (auto integ : {trap, expo})
    {
      const KelvinLaw  law(n, s, mu, integ, dt);
      KelvinLaw::State st;
      double           us = 0.0, dir = 1.0, prev_fs = 0.0, prev_uk = 0.0;
      int              slipping_steps = 0, reversals = 0, returns = 0;
      bool             was_slipping = false;
      for (int i = 0; i < 40000; ++i) // 2 full cycles
        {
          if (std::abs(us) >= 0.02 - 1e-12 && us * dir > 0)
            {
              dir = -dir;
              ++reversals;
            }
          const double du = dir * v * dt;
          us += du;
          const auto f = law.compute({un, 0.0, du, dt}, st);
          // the force never exceeds the cap (relative round-off 1e-12)
          ASSERT_LE(std::abs(f.fs), cap * (1 + 1e-12));
          // consistent internal variables: the series spring carries the returned force, and
          // the Kelvin unit, driven by |f| <= cap from rest, never strains beyond cap/K_k
          EXPECT_DOUBLE_EQ(-st.shear.f, f.fs);
          EXPECT_LE(std::abs(s.kk * st.shear.uk), cap * (1 + 1e-12));
          const bool slipping = std::abs(f.fs) >= cap * (1 - 1e-12);
          if (slipping)
            ++slipping_steps;
          if (was_slipping && !slipping)
            {
              // back on the viscoelastic branch: the first step off the cap puts the whole
              // increment into the chain (no slip): chain force change = K_m (du - du_k), to
              // round-off (1e-9 of the step's force change). The Kelvin dashpot keeps flowing
              // at its rate (f - K_k u_k)/C_k, so the force drops by a little more than K_m |du|
              // (up to 9 % here): that is the physics, not slip. Its flow over the step matches
              // the midpoint rule dt [(f - K_k u_k)^n + (f - K_k u_k)^{n+1}]/(2 C_k) to second
              // order (dt/tau = 2e-3, (dt/tau)^2 ~ 4e-6; tolerance 1e-4 relative).
              const double dchain = (-f.fs) - (-prev_fs);
              const double duk    = st.shear.uk - prev_uk;
              EXPECT_NEAR(dchain, s.km * (du - duk), 1e-9 * std::abs(dchain)) << i;
              const double rate0 = (-prev_fs - s.kk * prev_uk) / s.ck;
              const double rate1 = (-f.fs - s.kk * st.shear.uk) / s.ck;
              EXPECT_NEAR(duk, 0.5 * dt * (rate0 + rate1), 1e-4 * std::abs(duk)) << i;
              ++returns;
            }
          was_slipping = slipping;
          prev_fs      = f.fs;
          prev_uk      = st.shear.uk;
        }
      EXPECT_GE(reversals, 3);
      EXPECT_GE(returns, 3);            // left the cap after every reversal
      EXPECT_GT(slipping_steps, 10000); // it did slip, and for a long time
    }
}

TEST(Viscoelastic, SlipKelvinUnitCreepsUnderTheCap)
{
  // During a long slip at constant cap the shear Kelvin unit evolves under the capped force:
  // u_k(t) = cap/K_k + (u_k(t_s) - cap/K_k) exp(-K_k (t - t_s)/C_k). Exponential: exact for a
  // constant force (round-off 1e-12 of cap/K_k); trapezoidal: second order, dt K_k/C_k = 1e-3,
  // error ~1e-7, tolerance 1e-5.
  const KelvinParameters n{1e7, 1e7, 1e20}, s{1e7, 1e7, 1e6};
  const double           mu = 0.5, un = 0.01, cap = mu * 1e7 * un, dt = 1e-4;
  for (auto integ : {trap, expo})
    {
      const KelvinLaw  law(n, s, mu, integ, dt);
      KelvinLaw::State st;
      law.compute({un, 0.0, 0.0, dt}, st);
      // a big jump: slips at once, from a fresh (unstrained) Kelvin unit
      double du = 1.0;
      law.compute({un, 0.0, du, dt}, st);
      ASSERT_DOUBLE_EQ(st.shear.f, cap);
      // stays at the cap with the force already there: the prescribed-force step is exact
      const double uk_s = st.shear.uk;
      for (int i = 1; i <= 2000; ++i)
        {
          const auto f = law.compute({un, 0.0, 1e-3, dt}, st);
          // the cap itself relaxes by ~t/tau_n = 1e-16 (C_k = 1e20): 1e-12 relative
          ASSERT_NEAR(f.fs, -cap, 1e-12 * cap);
          const double ref = cap / s.kk + (uk_s - cap / s.kk) * std::exp(-s.kk * i * dt / s.ck);
          EXPECT_NEAR(st.shear.uk, ref, (integ == expo ? 1e-12 : 1e-5) * cap / s.kk);
        }
    }
}

// ---------------------------------------------------------------- opening, closing, no tension
TEST(Viscoelastic, ContactOpensAndClosesFresh)
{
  // The loop resets State on separation; the next contact starts at K_m u0 again (exact).
  for (auto integ : {trap, expo})
    {
      const KelvinLaw  law(seed, {4e6, 1e7, 1e6}, 0.5, integ, seed_dt);
      KelvinLaw::State st;
      for (int i = 0; i < 500; ++i)
        law.compute({seed_u0, 0.0, i == 0 ? 1e-3 : 0.0, seed_dt}, st);
      EXPECT_LT(st.normal.f, 0.9 * 1e7 * seed_u0); // relaxed somewhat
      st           = KelvinLaw::State{};           // contact opened
      const auto f = law.compute({0.02, 0.0, 2e-3, seed_dt}, st);
      EXPECT_DOUBLE_EQ(f.fn, 1e7 * 0.02);
      EXPECT_DOUBLE_EQ(f.fs, -4e6 * 2e-3);
      EXPECT_EQ(st.normal.uk, 0.0);
      EXPECT_EQ(st.shear.uk, 0.0);
    }
}

TEST(Viscoelastic, NoTensionGapAndRecovery)
{
  // Load, hold until u_k is large, then unload fast to an overlap below u_k: the chain comes off
  // (f_n = 0, shear force 0 with it), the Kelvin unit recovers freely, u_k(t) = u_k(t_0)
  // exp(-K_k t/C_k) (exponential: exact, 1e-12; trapezoidal: second order, dt K_k/C_k = 1e-3,
  // 1e-5), and the contact pushes again as soon as the overlap exceeds u_k.
  for (auto integ : {trap, expo})
    {
      const KelvinLaw  law(seed, seed, 0.5, integ, seed_dt);
      KelvinLaw::State st;
      for (int i = 0; i < 3000; ++i) // 3 s at 0.05 m: u_k -> 0.025 m
        law.compute({seed_u0, 0.0, i == 0 ? 1e-4 : 0.0, seed_dt}, st);
      const double uk0 = st.normal.uk;
      ASSERT_GT(uk0, 0.024);
      // unload to 0.01 m in one step: the chain end cannot follow (it is at u_k > 0.01)
      auto f = law.compute({0.01, -40.0, 0.0, seed_dt}, st);
      EXPECT_EQ(f.fn, 0.0);
      EXPECT_EQ(f.fs, 0.0);
      // the unloading step itself is a prescribed-force step from f^n to 0; from here on free
      const double uk1 = st.normal.uk;
      int          i   = 1;
      for (; i < 3000; ++i)
        {
          f                = law.compute({0.01, 0.0, 0.0, seed_dt}, st);
          const double ref = uk1 * std::exp(-1e7 * i * seed_dt / 1e7);
          if (ref < 0.01)
            break; // the chain reaches the surface again
          EXPECT_EQ(f.fn, 0.0);
          EXPECT_NEAR(st.normal.uk, ref, (integ == expo ? 1e-12 : 1e-5) * uk1);
          EXPECT_LE(st.normal.uk + st.normal.f / 1e7, uk1); // gap: the chain only shrinks
        }
      // re-engaged: pushing again within one step of u_k dropping below the overlap
      for (int j = 0; j < 3; ++j)
        f = law.compute({0.01, 0.0, 0.0, seed_dt}, st);
      EXPECT_GT(f.fn, 0.0);
      EXPECT_LT(f.fn, 1e7 * 0.01); // and below the elastic bound of a fresh contact
    }
}

// ---------------------------------------------------------------- the seed's Eq. 21
TEST(Viscoelastic, PaperEq21LiteralIsWrongForUnequalSprings)
{
  // REFERENCE.md 1 (errata): K_m = 1e7, K_k = 1e9, C_k = 1e7, dt = 1e-3 (dt/tau = 0.1). After
  // the seed's 5 s (500 tau) the literal Eq. 21 is > 10 % off the relaxed force (measured 20.8 %;
  // it does not settle: it keeps decaying towards zero at a dt-dependent rate, -4.6 % at 1 s,
  // -37 % at 10 s). The corrected trapezoidal update holds the relaxed force to 1e-9 (with the
  // overlap held, the relaxed state is its fixed point).
  const auto   unit = ViscoelasticUnit::kelvin(1e7, 1e9, 1e7);
  const double dt = 1e-3, relaxed = seed_u0 * unit.relaxed_stiffness();
  auto         paper = ViscoelasticUnit::instantaneous(unit.km * seed_u0);
  auto         fixed = paper;
  const auto   c     = unit.step(dt, trap);
  for (int i = 0; i < 5000; ++i)
    {
      paper_eq21_step(unit, 0.0, dt, paper);
      unit.advance_displacement(0.0, c, fixed);
    }
  EXPECT_GT(std::abs(paper.f - relaxed) / relaxed, 0.10);
  EXPECT_NEAR(fixed.f, relaxed, 1e-9 * relaxed);

  // With K_k = K_m the literal Eq. 21 is the general update (round-off, 1e-12).
  const auto equal = ViscoelasticUnit::kelvin(1e7, 1e7, 1e7);
  auto       a = ViscoelasticUnit::instantaneous(5e5), b = a;
  const auto ce = equal.step(dt, trap);
  for (int i = 0; i < 1000; ++i)
    {
      const double du = i < 500 ? 1e-5 : -1e-5;
      paper_eq21_step(equal, du, dt, a);
      equal.advance_displacement(du, ce, b);
      EXPECT_NEAR(a.f, b.f, 1e-12 * 5e5);
    }
}

TEST(Viscoelastic, InvalidConstantsThrow)
{
  EXPECT_THROW(KelvinLaw({0.0, 1e7, 1e7}, seed, 0.5, expo), cairn::InputError);
  EXPECT_THROW(KelvinLaw(seed, {1e7, 1e7, -1.0}, 0.5, expo), cairn::InputError);
  EXPECT_THROW(KelvinLaw(seed, seed, -0.1, expo), cairn::InputError);
  EXPECT_THROW(BurgersLaw({1e7, 1e7, 1e7, 0.0}, {1e7, 1e7, 1e7, 1.0}, 0.5, expo),
               cairn::InputError);
}

TEST(Viscoelastic, StoredEnergy)
{
  // Fresh contact: only the series springs are strained, E = f_n^2/(2 K_m) + f_s^2/(2 K_ms).
  const KelvinLaw         law(seed, {4e6, 1e7, 1e6}, 0.5, expo, seed_dt);
  KelvinLaw::State        st;
  const ContactKinematics k{0.02, 0.0, 1e-3, seed_dt};
  law.compute(k, st);
  EXPECT_DOUBLE_EQ(law.stored_energy(k, st), 0.5 * 1e7 * 0.02 * 0.02 + 0.5 * 4e6 * 1e-3 * 1e-3);
  // Relaxation at held overlap dissipates: the stored energy never grows (1e-12 round-off).
  double prev = law.stored_energy(k, st);
  for (int i = 0; i < 2000; ++i)
    {
      const ContactKinematics h{0.02, 0.0, 0.0, seed_dt};
      law.compute(h, st);
      const double e = law.stored_energy(h, st);
      EXPECT_LE(e, prev * (1 + 1e-12));
      prev = e;
    }
}

// Slip dissipation of a Kelvin contact (hard case 5): at the cap, the part of the shear
// increment that the chain does not take is slip; the chain end u_k + f/K_m moves only by
// the creep of its Kelvin unit (the force is constant), so over n steps of du the slip work
// is cap (n du - (u_k(t_n) - u_k(t_s))), with u_k(t) the analytic creep of
// SlipKelvinUnitCreepsUnderTheCap. Exponential update: exact up to round-off (1e-12).
TEST(Viscoelastic, SlipWorkKelvinIsCapTimesSlip)
{
  const KelvinParameters n{1e7, 1e7, 1e20}, s{1e7, 1e7, 1e6};
  const double           mu = 0.5, un = 0.01, cap = mu * 1e7 * un, dt = 1e-4, du = 1e-3;
  const KelvinLaw        law(n, s, mu, expo, dt);
  KelvinLaw::State       st;
  law.compute({un, 0.0, 0.0, dt}, st);
  law.compute({un, 0.0, 1.0, dt}, st); // slips at once
  const double uk_s  = st.shear.uk;
  double       work  = 0;
  const int    steps = 2000;
  for (int i = 1; i <= steps; ++i)
    {
      const KelvinLaw::State  before = st;
      const ContactKinematics kin{un, 0.0, du, dt};
      law.compute(kin, st);
      work += law.slip_work(kin, before, st);
    }
  const double uk_end = cap / s.kk + (uk_s - cap / s.kk) * std::exp(-s.kk * steps * dt / s.ck);
  const double ref    = cap * (steps * du - (uk_end - uk_s));
  EXPECT_NEAR(work, ref, 1e-10 * ref);
  // elastic steps (below the cap) dissipate nothing
  KelvinLaw::State e;
  law.compute({un, 0.0, 0.0, dt}, e);
  const KelvinLaw::State before = e;
  law.compute({un, 0.0, 1e-6, dt}, e);
  EXPECT_EQ(law.slip_work({un, 0.0, 1e-6, dt}, before, e), 0.0);
}
