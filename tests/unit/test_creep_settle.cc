// Unit tests of the creep pieces the tunnel's hold uses (dem/creep.h): the drop that counts
// losses only, and a contact put at rest at its force (settle_contact): its force kept by the
// explicit steps at the same geometry, and a later change of load creeping by the analytic
// compliance (REFERENCE.md 2.2). Hand-worked values; every tolerance is stated beside its check.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "dem/creep.h"
#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn::dem;

TEST(CreepDrop, LossesOnlyIgnoresAGainAndKeepsAProportionalLoss)
{
  // K_m = K_k = 1e7, t_r = 1 s, a step of ln 2 s: 1 - exp(-ln 2) = 1/2 exactly (to round-off).
  const ViscoelasticUnit u = ViscoelasticUnit::kelvin(1e7, 1e7, 1e7);
  const ChainCreepStep   c = ChainCreepStep::of(u, std::log(2.0));
  ASSERT_NEAR(c.relax, 0.5, 1e-15);
  // A loaded fresh contact (u_k = 0), f = (100, 50): each chain loses K_m (f/K_k)(1/2) = f/2,
  // in proportion: both measures give 1/2 (1e-12: a few roundings of numbers of order 1).
  KelvinContactState s;
  s.normal = {100.0, 0.0};
  s.shear  = {50.0, 0.0};
  EXPECT_NEAR(contact_drop({c, c}, s.normal, s.shear), 0.5, 1e-12);
  EXPECT_NEAR(contact_drop({c, c}, s.normal, s.shear, true), 0.5, 1e-12);
  // An unloaded contact whose Kelvin unit is still at its in-situ rest (f0 = 1000 N, u_k =
  // 1e-4 m) now carries f = 10 N: K_m du_c = 1e7 (1e-6 - 1e-4)/2 = -495 N, a gain of 49.5
  // times its force. The change measure says 49.5, the losses-only one 0.
  s.normal = {10.0, 1e-4};
  s.shear  = {0.0, 0.0};
  EXPECT_NEAR(contact_drop({c, c}, s.normal, s.shear), 49.5, 1e-10);
  EXPECT_EQ(contact_drop({c, c}, s.normal, s.shear, true), 0.0);
  // A normal loss past the clamp: f_n = 10 N, u_k = -1e-4 m (a unit that would push the
  // contact open): K_m du_c = 1e7 (1e-6 + 1e-4)/2 = 505 N > f_n, clamped at 0: the whole force
  // goes, a drop of 1 (exactly: f - hypot(0, 0) over f).
  s.normal = {10.0, -1e-4};
  EXPECT_EQ(contact_drop({c, c}, s.normal, s.shear, true), 1.0);
}

TEST(CreepSettle, ContactAtRestKeepsItsForceAndStopsCreeping)
{
  // K_m = 3e7, K_k = 1e7: settled, u_k = f/K_k for both chains, the forces untouched; a creep
  // step of any length then moves nothing (du_k = (f/K_k - u_k) relax = 0 exactly, since u_k
  // is f (1/K_k) computed as the step computes it: their difference is 0 in floating point).
  const ViscoelasticUnit u = ViscoelasticUnit::kelvin(3e7, 1e7, 1e7);
  const ContactCreepStep c{ChainCreepStep::of(u, 1e3), ChainCreepStep::of(u, 1e3)};
  KelvinContactState     s;
  s.normal = {250.0, 0.0};
  s.shear  = {-40.0, 3e-6};
  settle_contact(c, s);
  EXPECT_EQ(s.normal.f, 250.0);
  EXPECT_EQ(s.shear.f, -40.0);
  EXPECT_EQ(s.normal.uk, 250.0 * (1.0 / 1e7));
  EXPECT_EQ(s.shear.uk, -40.0 * (1.0 / 1e7));
  creep_contact(c, s);
  EXPECT_EQ(s.normal.f, 250.0);
  EXPECT_EQ(s.shear.f, -40.0);
  // A fresh contact (not loaded) is left as it is.
  KelvinContactState fresh;
  settle_contact(c, fresh);
  EXPECT_FALSE(fresh.loaded());
  EXPECT_EQ(fresh.normal.uk, 0.0);
}

namespace
{
  /// Explicit steps of a contact law at a fixed overlap and no shear increment.
  template <typename Law>
  void
  hold(const Law &law, double overlap, double dt, int steps, typename Law::State &st)
  {
    for (int k = 0; k < steps; ++k)
      law.compute({overlap, 0.0, 0.0, dt}, st);
  }
} // namespace

TEST(CreepSettle, ExplicitStepsAtFixedGeometryKeepTheSettledForce)
{
  // A Kelvin pair at a fixed overlap of 1e-4 m: K_m = 3e7, K_k = 1e7 (t_r = 1 s), formed with
  // f = K_m u = 3000 N and a shear force, then 20 explicit steps of 0.05 s (one t_r: the
  // Kelvin unit half-way, the force relaxing towards K_m K_k/(K_m + K_k) u). Settled there, the
  // chain is at rest at its force: at the same overlap the explicit steps must keep f and
  // u_k = f/K_k for ever (here 2000 steps, 100 t_r). Both integrators; 1e-12 relative: the
  // step's affine map applied to a fixed point, a few roundings per step that do not grow.
  const KelvinParameters kn{3e7, 1e7, 1e7}, ks{1e7, 1e7, 1e7};
  const double           u = 1e-4, dt = 0.05;
  for (const auto integ :
       {ViscoelasticIntegrator::exponential, ViscoelasticIntegrator::trapezoidal})
    {
      const KelvinLaw        law(kn, ks, 10.0, integ, dt);
      const ContactCreepStep c = creep_step_of(law, 1.0);
      KelvinContactState     st;
      law.compute({u, 0.0, 2e-5, dt}, st); // fresh: f_n = 3000 N, f_s = 200 N
      hold(law, u, dt, 20, st);
      ASSERT_GT(st.normal.f, 0.0);
      ASSERT_LT(st.normal.f, 0.9 * kn.km * u); // it has relaxed
      settle_contact(c, st);
      const double fn = st.normal.f, fs = st.shear.f;
      hold(law, u, dt, 2000, st);
      EXPECT_NEAR(st.normal.f, fn, 1e-12 * fn) << static_cast<int>(integ);
      EXPECT_NEAR(st.normal.uk, fn / kn.kk, 1e-12 * fn / kn.kk) << static_cast<int>(integ);
      EXPECT_NEAR(st.shear.f, fs, 1e-12 * std::abs(fs)) << static_cast<int>(integ);
      EXPECT_NEAR(st.shear.uk, fs / ks.kk, 1e-12 * std::abs(fs) / ks.kk) << static_cast<int>(integ);
    }
  // The Kelvin unit of a Burgers pair likewise, C_m = 1e30 N s/m so that its dashpot's flow
  // in the 100 s, f t K_m/C_m ~ 1e-14 N, is below round-off: the force stays to 1e-12.
  const BurgersParameters  bn{3e7, 1e7, 1e7, 1e30}, bs{1e7, 1e7, 1e7, 1e30};
  const BurgersLaw         law(bn, bs, 10.0, ViscoelasticIntegrator::exponential, dt);
  ViscoelasticContactState st;
  law.compute({u, 0.0, 2e-5, dt}, st);
  hold(law, u, dt, 20, st);
  settle_contact(creep_step_of(law, 1.0), st);
  const double fn = st.normal.f;
  hold(law, u, dt, 2000, st);
  EXPECT_NEAR(st.normal.f, fn, 1e-12 * fn);
  EXPECT_NEAR(st.normal.uk, fn / bn.kk, 1e-12 * fn / bn.kk);
}

TEST(CreepSettle, BallOnAWallSettledKeepsItsPlaceAndCreepsByTheAddedLoad)
{
  // One ball on a fixed floor, rotation fixed, pushed by (F_x, -F_0): its one ball-wall Kelvin
  // contact carries F_0 in the normal and F_x in the shear chain. In equilibrium and settled,
  // (a) explicit steps leave the ball where it is and the floor's force at F_0; (b) the push
  // raised to F_1 then creeps the ball down by (F_1 - F_0) j_n(t) (REFERENCE.md 2.2, t from
  // the change; j(t) = 1/K_m + (1/K_k)(1 - exp(-K_k t/C_k)): the settled unit carries F_0 at
  // rest, so only the added load creeps, the chain being linear) while x, under the unchanged
  // F_x, stays. Tolerances: each equilibrium stops at an unbalanced ratio below 1e-9, so the
  // ball is off its equilibrium by about 1e-9 of F/K_m; the explicit steps' own time (~2e-4 s
  // each against t_r = 1e8 s) adds below 1e-7 of the creep: 1e-6 of the elastic displacement
  // (a) and of the creep (b). Settled without the offset, the normal force would drop to
  // F_0 (1 - K_m/K_k) < 0 in the first step and the ball would sink by ~F_0/K_k = 2e-4 m.
  const double      Fx = 300, F0 = 1000, F1 = 1500;
  test::BallOnAWall w(Vec2(Fx, -F0));
  Simulation       &sim     = w.sim;
  CreepStepper     &stepper = w.stepper;
  const auto       &n = w.normal, &s = w.shear;
  bool              converged = w.converged;
  ASSERT_TRUE(converged);
  stepper.step(sim); // a creep step: the Kelvin units part-way, settled from there
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  sim.settle_viscous_units();
  const auto start = sim.gather_balls();
  sim.cycle(5000);
  const auto   held = sim.gather_balls();
  const double fy   = sim.contact_force(0).y();
  if (rank == 0)
    {
      const double dn = F0 / n.km, ds = Fx / s.km;
      EXPECT_NEAR(held[0].x.y(), start[0].x.y(), 1e-6 * dn);
      EXPECT_NEAR(held[0].x.x(), start[0].x.x(), 1e-6 * ds);
      EXPECT_NEAR(fy, F0, 1e-6 * F0);
    }

  const double t1 = sim.time(); // the load changes here
  sim.set_external_force(0, Vec2(Fx, -F1));
  stepper.equilibrate(sim, converged);
  ASSERT_TRUE(converged);
  const ViscoelasticUnit un = w.law.normal;
  for (int k = 0; k < 6; ++k)
    {
      const CreepStepReport r = stepper.step(sim);
      ASSERT_TRUE(r.converged);
      const auto all = sim.gather_balls();
      if (rank != 0)
        continue;
      const double t   = sim.time() - t1;
      const double ref = (F1 - F0) * (1.0 / un.km + (1.0 - std::exp(-un.kk * t / un.ck)) / un.kk);
      EXPECT_NEAR(start[0].x.y() - all[0].x.y(), ref, 1e-6 * ref) << "t " << t;
      EXPECT_NEAR(all[0].x.x(), start[0].x.x(), 1e-6 * Fx / s.km) << "t " << t;
    }
}
