// Unit tests of the creep step (dem/creep.h) against the closed forms of constant-force creep,
// REFERENCE.md 2.2: u(t) = F/K_m + (F/K_k)(1 - exp(-K_k t/C_k)) (+ F t/C_m for Burgers).
// Every tolerance is stated and justified next to its check.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <vector>

#include "dem/creep.h"
#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn::dem;

namespace
{
  /// Creep compliance of the Burgers chain times F (cm = 0: generalized Kelvin, no C_m term).
  double
  creep(const ViscoelasticUnit &u, double f, double t)
  {
    return f / u.km + f / u.kk * (1.0 - std::exp(-u.kk * t / u.ck)) + f * t * u.inv_cm;
  }

  /// Creep steps of every size from 1e-4 to 1e3 retardation times, in an irregular order.
  const std::vector<double> steps_over_tr = {1e-4, 0.3, 10.0, 1e3, 0.01, 2.5, 100.0, 1e-2, 7.0};
} // namespace

TEST(Creep, KelvinChainUnderConstantForceIsExactForAnyStep)
{
  // One chain under a constant force F, steps of any size: creep at fixed end (the kernel),
  // then the end moves by du_c and the force comes back to F (the equilibrium of a single
  // chain). The end must be at F j(t) after every step. The Kelvin unit's update is the exact
  // semigroup u_k(t + h) = F/K_k + (u_k - F/K_k) exp(-K_k h/C_k): only round-off, a few ulp
  // per step over 9 steps; 1e-13 relative.
  const ViscoelasticUnit    u  = ViscoelasticUnit::kelvin(1e7, 2e7, 2e9); // t_r = C_k/K_k = 100 s
  const double              tr = u.ck / u.kk, F = 1e3;
  KelvinContactState::Chain s{F, 0.0}; // instantaneous elastic state
  double                    t = 0, end = F / u.km;
  for (const double h : steps_over_tr)
    {
      const ChainCreepStep c  = ChainCreepStep::of(u, h * tr);
      const double         du = creep_chain(c, true, s);
      // at fixed end the series spring lost K_m du
      EXPECT_NEAR(s.f, F - u.km * du, 1e-12 * F);
      EXPECT_NEAR(s.uk + s.f / u.km, end, 1e-13 * end); // the end did not move
      s.f = F;
      end += du;
      t += h * tr;
      EXPECT_NEAR(s.uk + s.f / u.km, creep(u, F, t), 1e-13 * creep(u, F, t)) << "t/t_r " << t / tr;
    }
}

TEST(Creep, BurgersChainUnderConstantForceIsExactForAnyStep)
{
  // The same for the Burgers chain: the dashpot's creep F h/C_m is exact for constant force.
  // 1e-13 relative as above.
  const ViscoelasticUnit  u  = ViscoelasticUnit::burgers(1e7, 5e6, 5e8, 1e12); // C_m/K_m = 1e5 s
  const double            tr = u.ck / u.kk, F = -2e3; // a shear chain pushed the other way
  ViscoelasticUnit::State s = ViscoelasticUnit::instantaneous(F);
  double                  t = 0;
  for (const double h : steps_over_tr)
    {
      const double du = creep_chain(ChainCreepStep::of(u, h * tr), false, s);
      EXPECT_NEAR(s.f, F - u.km * du, 1e-12 * std::abs(F));
      s.f = F;
      t += h * tr;
      const double ref = creep(u, F, t);
      EXPECT_NEAR(s.uk + s.uc + s.f / u.km, ref, 1e-13 * std::abs(ref)) << "t/t_r " << t / tr;
    }
}

TEST(Creep, KernelIsTheExactPrescribedForceStepAtConstantForce)
{
  // The creep of the units is ViscoelasticUnit::advance_force with f1 = f (exponential
  // integrator), an independent implementation (phi functions); the two agree to round-off,
  // 1e-12 relative, for steps from 1e-3 to 1e3 retardation times.
  const ViscoelasticUnit u = ViscoelasticUnit::burgers(2e7, 1e7, 1e9, 1e13);
  for (const double h : {1e-3, 0.1, 1.0, 10.0, 1e3})
    {
      const double            dt = h * u.ck / u.kk;
      ViscoelasticUnit::State a{500.0, 2e-5, 1e-6}, b = a;
      creep_chain(ChainCreepStep::of(u, dt), false, a);
      u.advance_force(b.f, u.step(dt, ViscoelasticIntegrator::exponential), b);
      EXPECT_NEAR(a.uk, b.uk, 1e-12 * std::abs(b.uk)) << h;
      EXPECT_NEAR(a.uc, b.uc, 1e-12 * std::abs(b.uc)) << h;
    }
}

TEST(Creep, NormalChainIsClampedAtZeroAndTheDropIsItsLoss)
{
  // K_m/K_k = 3: a long step from the instantaneous state takes du_c ~ F/K_k, K_m du_c = 3 F:
  // the normal chain stops at 0 (no tension), the shear chain (no clamp) goes to F - 3F.
  // contact_drop predicts |K_m du_c| over |(f_n, f_s)| before the step, 3 for both chains
  // alike. Exact arithmetic on these numbers up to exp(-1000) = 0: 1e-12.
  const ViscoelasticUnit u = ViscoelasticUnit::kelvin(3e7, 1e7, 1e7); // t_r = 1 s
  const ChainCreepStep   c = ChainCreepStep::of(u, 1000.0);
  KelvinContactState     st;
  st.normal = {100.0, 0.0};
  st.shear  = {100.0, 0.0};
  EXPECT_NEAR(contact_drop({c, c}, st.normal, st.shear), 3.0, 1e-12);
  creep_chain(c, true, st.normal);
  creep_chain(c, false, st.shear);
  EXPECT_EQ(st.normal.f, 0.0);
  EXPECT_NEAR(st.normal.uk, 1e-5, 1e-12 * 1e-5);
  EXPECT_NEAR(st.shear.f, -200.0, 1e-12 * 200);
  // A fresh contact (normal.f < 0 marks it) is left alone.
  KelvinContactState fresh;
  creep_contact({c, c}, fresh);
  EXPECT_FALSE(fresh.loaded());
}

TEST(Creep, RelativeForceChangeMergesByPair)
{
  // Hand-worked: mean |F| before = (5 + 1)/2 = 3; pair (1,2) changes by |(3,4)-(0,4)| = 3,
  // pair (1,3) disappears (change 1), pair (2,3) appears with |F| = 6: largest 6, ratio 2.
  const std::vector<KeyedForce> before = {{{1, 2}, 3, 4, 0}, {{1, 3}, 1, 0, 0}};
  const std::vector<KeyedForce> after  = {{{1, 2}, 0, 4, 0}, {{2, 3}, 6, 0, 0}};
  EXPECT_DOUBLE_EQ(relative_force_change(before, after), 2.0);
  EXPECT_DOUBLE_EQ(relative_force_change(before, before), 0.0);
}

TEST(Creep, BallOnAWallCreepsAsItsTwoChains)
{
  // One ball on a fixed floor, rotation fixed, pushed by a constant force (F_x, -F_y): its
  // one contact carries F_y in the normal and F_x in the shear chain, each under constant
  // force, so the ball's displacement is (F_x j_s(t), -F_y j_n(t)) whatever the shapes of
  // the two chains (here different). Creep steps from 0.1 to 10 retardation times through
  // the engine. Tolerance 1e-6 of the displacement: each equilibrium stops at an unbalanced
  // ratio below 1e-9 (the displacement is off by that fraction of F/K_m), and the explicit
  // steps' own time (thousands of steps of ~2e-4 s against t_r >= 2e7 s) sees the force off F
  // only in the transient after each creep step: below 1e-7 of the creep.
  const double      Fx = 300, Fy = 1000;
  test::BallOnAWall w(Vec2(Fx, -Fy));
  Simulation       &sim     = w.sim;
  CreepStepper     &stepper = w.stepper;
  const double      R       = w.R;
  ASSERT_TRUE(w.converged) << sim.diagnostics().unbalanced_ratio << " after " << sim.step();
  const ViscoelasticUnit un = w.law.normal, us = w.law.shear;
  int                    rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (int k = 0; k < 8; ++k)
    {
      const CreepStepReport r = stepper.step(sim);
      ASSERT_TRUE(r.converged);
      const auto all = sim.gather_balls();
      if (rank != 0)
        continue;
      const double t = sim.time(); // creep steps + explicit steps
      EXPECT_NEAR(all[0].x.x(), creep(us, Fx, t), 1e-6 * creep(us, Fx, t)) << "t " << t;
      EXPECT_NEAR(R - all[0].x.y(), creep(un, Fy, t), 1e-6 * creep(un, Fy, t)) << "t " << t;
    }
  // the time is the creep steps' and the explicit steps' (at a constant explicit step);
  // round-off of the sums of ~1e4 terms: 1e-12 relative
  EXPECT_NEAR(sim.time(),
              stepper.state().creep_time + sim.step() * sim.time_step(),
              1e-12 * sim.time());
}
