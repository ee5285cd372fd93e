// Viscous flat joints (dem/bond/flat_joint.h, Viscosity): every element's normal and shear
// spring in series with a generalized Kelvin (or Burgers) chain of one shape, advanced in the
// creep steps (dem/creep.h).
//
// Reference: the creep compliance of the chain (REFERENCE.md 2). One interface of N = 2
// elements (length l = R each, lambda = 1, unbreakable) between a fixed ball and a ball
// loaded by a constant force F, free along the force only (rotations fixed, so both
// elements carry F/2 and theta = 0). Each element is a chain K_m, K_k || C_k (and C_m), so the
// relative displacement of the balls under a constant force is the instantaneous one times
//   j(t)/j(0) = 1 + (K_m/K_k)(1 - exp(-K_k t/C_k)) [+ K_m t/C_m, Burgers],
// the instantaneous one F/(k_n 2R) = F/E* normal, F/(k_s 2R) = k* F/E* shear (the interface's
// springs), t the creep time (the sum of the creep steps: the chains advance only in them).
// The scheme is exact at constant force for any step (the elements' forces come back to F/2
// in each equilibrium), so the tolerance is set by the equilibrium (unbalanced-force ratio
// 1e-10, a relative force error of that order per equilibrium, about 10 of them) and by the
// geometry (a shear displacement of 3e-5 R turns the line of centres by that angle: terms of
// its square, 1e-9): 1e-8 relative (measured: at most 2e-10).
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
  constexpr double R = 0.05, E = 1e9, k_star = 2;
  constexpr double ratio = 0.5;      ///< K_k/K_m: the creep ends at 1 + 1/ratio = 3 times
  constexpr double tau   = 1000.0;   ///< C_k/K_k (s)
  constexpr double tau_m = 50 * tau; ///< C_m/K_m (s), Burgers

  FlatJointLaw
  joint(bool viscous, bool burgers)
  {
    FlatJointLaw fj;
    fj.modulus         = E; // k_n = E / (2 R): the interface's k_n 2 R = E
    fj.stiffness_ratio = k_star;
    fj.elements        = 2;
    fj.friction        = 0.5;
    fj.viscosity.on    = viscous;
    for (auto *c : {&fj.viscosity.normal, &fj.viscosity.shear})
      {
        c->kk_over_km  = ratio;
        c->retardation = tau;
        c->inv_maxwell = burgers ? 1 / tau_m : 0.0;
      }
    return fj;
  }

  /// j(t)/j(0) of the chain.
  double
  compliance(double t, bool burgers)
  {
    return 1 - std::expm1(-t / tau) / ratio + (burgers ? t / tau_m : 0.0);
  }

  /// The balls 1e-6 m apart (the interface installed stress-free at that gap), ball 0 fixed,
  /// ball 1 free along `force` only, the force applied in 8 increments to equilibrium.
  PulledPair
  held(const FlatJointLaw &fj, const Vec2 &force)
  {
    const LinearLaw law = pulled_pair_law();
    PulledPair      h;
    h.sim = std::make_unique<Simulation>(
      MPI_COMM_WORLD, box(1), pulled_pair_parameters(), law, stop_law());
    BallPair pair = ball_pair(R, 1e-6);
    pair.a.fixity = dof_all;
    pair.b.fixity = (force.x() != 0 ? dof_y : dof_x) | dof_rotation;
    add_pair(*h.sim, pair);
    BondStrengths s;
    s.tensile_mean = 1e15; // unbreakable
    s.shear_mean   = 1e15;
    EXPECT_EQ(h.sim->install_bonds(fj, s, 2e-6), 1);
    CreepParameters cp;
    cp.initial_step      = 1e15;
    cp.maximum_step      = 1e15;
    cp.equilibrium_ratio = 1e-10;
    h.stepper            = std::make_unique<CreepStepper>(cp);
    bool converged       = false;
    for (int k = 1; k <= 8; ++k)
      {
        h.sim->set_external_force(1, k * force / 8);
        h.stepper->equilibrate(*h.sim, converged);
      }
    EXPECT_TRUE(converged);
    return h;
  }

  /// The loaded ball's displacement from its stress-free position (all ranks).
  Vec2
  displacement(const Simulation &sim)
  {
    double     u[2] = {0, 0};
    const auto all  = sim.gather_balls();
    if (!all.empty())
      {
        u[0] = all[1].x.x() - (R + 0.5e-6);
        u[1] = all[1].x.y();
      }
    MPI_Bcast(u, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    return Vec2(u[0], u[1]);
  }

  /// Holds the pair by creep steps to creep times tau, 3 tau, 10 tau, 30 tau and 100 tau (the
  /// steps grow to 10 tau and more) and checks the displacement along the force against the
  /// instantaneous one `u0` (> 0) times j(t)/j(0).
  void
  check_creep(const FlatJointLaw &fj, const Vec2 &force, double u0, bool burgers)
  {
    PulledPair   h   = held(fj, force);
    const Vec2   dir = force / force.norm();
    const double e0  = displacement(*h.sim).dot(dir);
    EXPECT_NEAR(e0 / u0, 1.0, 1e-8) << "instantaneous";
    double largest = 0;
    for (const double t : {tau, 3 * tau, 10 * tau, 30 * tau, 100 * tau})
      {
        while (h.stepper->state().creep_time < t)
          {
            const auto r = h.stepper->step(*h.sim, t - h.stepper->state().creep_time);
            ASSERT_TRUE(r.converged);
            largest = std::max(largest, r.step);
          }
        const double u = displacement(*h.sim).dot(dir);
        EXPECT_NEAR(u / (u0 * compliance(t, burgers)), 1.0, 1e-8) << "t = " << t / tau << " tau";
      }
    EXPECT_GE(largest, 10 * tau);
    EXPECT_EQ(cracks(*h.sim), 0);
  }
} // namespace

TEST(ViscousFlatJoint, KelvinPairCreepsAsTheChainUnderCompression)
{
  const double F = 1000; // 1e-6 m closing, 3e-6 m at the end
  check_creep(joint(true, false), Vec2(-F, 0), F / E, false);
}

TEST(ViscousFlatJoint, KelvinPairCreepsAsTheChainUnderTension)
{
  const double F = 1000;
  check_creep(joint(true, false), Vec2(F, 0), F / E, false);
}

TEST(ViscousFlatJoint, KelvinPairCreepsAsTheChainInShear)
{
  const double F = 250; // 1e-6 m of shear, 3e-6 m at the end
  check_creep(joint(true, false), Vec2(0, F), k_star * F / E, false);
}

TEST(ViscousFlatJoint, BurgersPairAddsTheSecondaryCreep)
{
  const double F = 1000;
  check_creep(joint(true, true), Vec2(-F, 0), F / E, true);
  check_creep(joint(true, true), Vec2(F, 0), F / E, true);
  check_creep(joint(true, true), Vec2(0, F / 4), k_star * F / 4 / E, true);
}

TEST(ViscousFlatJoint, ElasticJointDoesNotCreep)
{
  // Viscosity off: a creep step changes nothing but the time. The pair held under tension
  // and shear, then one run with a creep step of 100 tau and one without, the same explicit
  // steps after it: bonds and balls bitwise equal (tolerance 0). The same with viscosity on
  // moves the ball (the check that the comparison can fail).
  for (const bool viscous : {false, true})
    {
      PulledPair a = held(joint(viscous, false), Vec2(1000, 0));
      PulledPair b = held(joint(viscous, false), Vec2(1000, 0));
      a.sim->advance_creep(100 * tau);
      a.sim->cycle(2000);
      b.sim->cycle(2000);
      const auto ba = a.sim->gather_bonds(), bb = b.sim->gather_bonds();
      const Vec2 ua = displacement(*a.sim), ub = displacement(*b.sim);
      int        rank;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      if (!viscous)
        {
          EXPECT_EQ(std::memcmp(ua.data(), ub.data(), 2 * sizeof(double)), 0);
          if (rank == 0)
            {
              ASSERT_EQ(ba.size(), 1u);
              ASSERT_EQ(bb.size(), 1u);
              EXPECT_EQ(std::memcmp(&ba[0], &bb[0], sizeof(BondRecord)), 0);
            }
        }
      else
        EXPECT_GT(ua.x(), 1.5 * ub.x()); // crept open (on its way from 1 to 3 times)
    }
}

TEST(ViscousFlatJoint, MidHoldCheckpointResumesBitwise)
{
  // A Burgers pair under tension and shear, 6 creep steps into its hold, checkpointed and
  // read into a new engine: both step on 8 creep steps to the same state (creep time, time,
  // ball position; tolerance 0: the elements' creep closings and Kelvin units are part of the
  // checkpoint, and a run that lost them would jump back to the instantaneous displacement).
  PulledPair a = held(joint(true, true), Vec2(1000, 0));
  for (int k = 0; k < 6; ++k)
    a.stepper->step(*a.sim);
  PulledPair b = resumed(a);
  EXPECT_TRUE(b.sim->bonds_creep());
  for (int k = 0; k < 8; ++k)
    {
      a.stepper->step(*a.sim);
      b.stepper->step(*b.sim);
    }
  EXPECT_EQ(a.stepper->state().creep_time, b.stepper->state().creep_time);
  EXPECT_EQ(a.stepper->state().explicit_steps, b.stepper->state().explicit_steps);
  EXPECT_EQ(a.sim->time(), b.sim->time());
  const Vec2 ua = displacement(*a.sim), ub = displacement(*b.sim);
  EXPECT_EQ(std::memcmp(ua.data(), ub.data(), 2 * sizeof(double)), 0);
  EXPECT_GT(ua.x(), 1.1e-6); // it crept (1e-6 m instantaneous)
  expect_same_bond(*a.sim, *b.sim);
}

namespace
{
  // The kernel alone: grains of radius 0.5 m, lambda = 1, N = 2 elements of l = 0.5 m;
  // k_n = 1e9 Pa/m (K_m = k_n l = 5e8 N/m per element), every element slit (unbonded).
  constexpr double Rk = 0.5, kn = 1e9, lk = 0.5;

  FlatJointLaw
  slit_law()
  {
    FlatJointLaw fj  = joint(true, false);
    fj.modulus       = kn * 2 * Rk;
    fj.slit_fraction = 1;
    return fj;
  }

  FlatJointLaw::State
  slit_state(const FlatJointLaw &fj)
  {
    BondStrengths s;
    Random        rng(1);
    return fj.install(rng, s, BondedPair{});
  }

  void
  kernel_step(const FlatJointLaw &fj, FlatJointLaw::State &st, double u)
  {
    fj.step(fj.section(Rk, Rk), BondMotion{Rk, Rk, u, 0, 0, 0}, st, [](const BondBreak &) {});
  }
} // namespace

TEST(ViscousFlatJoint, UnbondedElementCreepsUnderCompressionOnly)
{
  // Hand values of the exact update: an unbonded element compressed by g carries k_n l g; one
  // creep step Dt = tau/10 closes it by g_c = (F/K_k)(1 - exp(-1/10)) (u_k from 0), its
  // force then k_n l (g - g_c) at the same closing (relative 1e-14: a few roundings). Opened
  // (g < 0) it carries nothing, so its creep is the Kelvin unit's recovery, g_c -= u_k (1 -
  // exp(-1/10)), and
  // the force stays 0 (no tension); closed again by less than g_c it still carries nothing.
  const FlatJointLaw  fj = slit_law();
  const auto          s  = fj.section(Rk, Rk);
  FlatJointLaw::State st = slit_state(fj);
  ASSERT_EQ(st.bonded_elements(2), 0);
  const double g = 1e-6, km = kn * lk, kk = ratio * km, relax = -std::expm1(-0.1);
  kernel_step(fj, st, g);
  EXPECT_NEAR(st.fn / (2 * km * g), 1.0, 1e-14);
  const auto c = fj.creep_step(0.1 * tau);
  fj.creep(c, s, st, st);
  const double gc = km * g / kk * relax;
  for (int e = 0; e < 2; ++e)
    {
      EXPECT_NEAR(st.element[e].gc / gc, 1.0, 1e-14);
      EXPECT_NEAR(st.element[e].ukn / gc, 1.0, 1e-14);
    }
  kernel_step(fj, st, g);
  EXPECT_NEAR(st.fn / (2 * km * (g - gc)), 1.0, 1e-12);
  kernel_step(fj, st, -g); // open
  EXPECT_EQ(st.fn, 0.0);
  fj.creep(c, s, st, st);
  EXPECT_NEAR(st.element[0].gc / (gc - gc * relax), 1.0, 1e-14);
  kernel_step(fj, st, 0.5 * (gc - gc * relax)); // closed by less than its creep closing
  EXPECT_EQ(st.fn, 0.0);
  EXPECT_EQ(st.m, 0.0);
}
