// A single parallel bond under pure tension, pure shear and pure bending (REFERENCE.md 3.1):
// it must break at the analytic load, in the right mode. The balls' motion is prescribed so
// the load grows by a known increment per step; the break step is then known in closed form
// and the load at failure is within one increment (1e-6 of the strength) of the strength.
// On more than one rank (the two balls on different ranks, the bond shared) the same tests run
// with 100 times larger increments, so that they stay fast; the bracket check is the same.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn::dem;
using namespace cairn::dem::test;

namespace
{
  constexpr double R = 0.2, gap = 1e-6, E = 20e9, sigma_c = 30e6, tau_c = 25e6, dt = 1e-5;

  struct Result
  {
    long        steps         = -1;
    BondFailure mode          = BondFailure::none;
    long        inside_grains = 0; ///< the bonds the installation counted inside grains
  };

  /// Two bonded balls; b gets velocity vb and spins omega_b, a spins omega_a; the bond's
  /// strengths with `grains`.
  Result
  run(const Vec2 &vb, double omega_a, double omega_b, long max_steps, const Grains &grains = {})
  {
    const LinearLaw law = linear_law(1e8, 1e8, 0.5);
    Simulation      sim(MPI_COMM_WORLD, box(2), undamped(dt), law, law);
    BallPair        pair = ball_pair(R, gap);
    pair.a.fixity = pair.b.fixity = dof_all;
    pair.a.omega                  = omega_a;
    pair.b.v                      = vb;
    pair.b.omega                  = omega_b;
    add_pair(sim, pair);
    ParallelBondLaw bond;
    bond.modulus           = E;
    bond.stiffness_ratio   = 2.0;
    bond.radius_multiplier = 1.0;
    BondStrengths s;
    s.tensile_mean = sigma_c;
    s.shear_mean   = tau_c;
    s.grains       = grains;
    EXPECT_EQ(sim.install_bonds(bond, s, 2 * gap), 1);
    Result r;
    for (long k = 0; k < max_steps; ++k)
      {
        sim.cycle(1);
        if (sim.diagnostics().cracks_tension + sim.diagnostics().cracks_shear > 0)
          break;
      }
    const auto cracks = sim.gather_cracks();
    int        rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0 && cracks.size() == 1)
      {
        r.steps = static_cast<long>(cracks[0].step) + 1; // increments applied
        r.mode  = cracks[0].mode;
      }
    long buf[2] = {r.steps, static_cast<long>(r.mode)};
    MPI_Bcast(buf, 2, MPI_LONG, 0, MPI_COMM_WORLD);
    return {buf[0], static_cast<BondFailure>(buf[1]), sim.bonds_inside_grains()};
  }

  const double Rbar = R, A = 2 * Rbar, I = 2.0 / 3.0 * Rbar * Rbar * Rbar;
  const double kn = E / (2 * R), ks = kn / 2.0;

  /// Load increments are 100 times coarser on several ranks (each step costs messages there).
  double
  coarse()
  {
    int size;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size > 1 ? 100.0 : 1.0;
  }
} // namespace

TEST(ParallelBond, PureTensionBreaksAtTheTensileStrength)
{
  // dF_n = kn A v dt per step; failure when -F_n / A = sigma_c: n* = ceil(sigma_c / (kn v dt)).
  const double v   = 6e-5 * coarse();
  const double inc = kn * A * v * dt;
  const long   n   = static_cast<long>(std::ceil(sigma_c * A / inc));
  const Result r   = run(Vec2(v, 0), 0, 0, 2 * n);
  EXPECT_EQ(r.mode, BondFailure::tension);
  EXPECT_LE(std::abs(r.steps - n), 1);
  EXPECT_LT(std::abs(r.steps * inc / (sigma_c * A) - 1), 1e-6 * coarse());
}

TEST(ParallelBond, PureShearBreaksAtTheShearStrength)
{
  // Both balls spin the same way: du_s = -omega (d_a + d_b) dt, no relative rotation, no
  // change of the geometry; dF_s = ks A |du_s|, failure when |F_s| / A = tau_c.
  const double w   = 1e-4 * coarse();
  const double arm = 2 * (R + gap / 2);
  const double inc = ks * A * w * arm * dt;
  const long   n   = static_cast<long>(std::ceil(tau_c * A / inc));
  const Result r   = run(Vec2::Zero(), w, w, 2 * n);
  EXPECT_EQ(r.mode, BondFailure::shear);
  EXPECT_LE(std::abs(r.steps - n), 1);
  EXPECT_LT(std::abs(r.steps * inc / (tau_c * A) - 1), 1e-6 * coarse());
}

TEST(ParallelBond, PureBendingBreaksInTension)
{
  // Counter-rotation: du_s = 0 (equal radii), dtheta = 2 omega dt, dM = kn I dtheta;
  // failure when |M| Rbar / I = sigma_c.
  const double w   = 1e-4 * coarse();
  const double inc = kn * I * 2 * w * dt;
  const long   n   = static_cast<long>(std::ceil(sigma_c * I / Rbar / inc));
  const Result r   = run(Vec2::Zero(), -w, w, 2 * n);
  EXPECT_EQ(r.mode, BondFailure::tension);
  EXPECT_LE(std::abs(r.steps - n), 1);
  EXPECT_LT(std::abs(r.steps * inc * Rbar / I / sigma_c - 1), 1e-6 * coarse());
}

TEST(ParallelBond, MeanPairForceOfTheUnbalancedRatioCountsTheBond)
{
  // Two bonded balls pulled apart by +-F (external forces), local damping to rest: the bond
  // carries F and the balls no longer touch, so the only pair force is the bond's. The ratio's
  // mean force between pairs must be F (before bonds were counted it was 0 and the ratio 1).
  SimulationParameters p;
  p.local_damping     = 0.7;
  const LinearLaw law = linear_law(1e8, 1e8, 0.5);
  Simulation      sim(MPI_COMM_WORLD, box(2), p, law, law);
  const double    F    = 1e5; // N: stretches the bond by F / (kbar_n A) = 5e-6 m
  BallPair        pair = ball_pair(R, gap);
  pair.a.f_ext         = Vec2(-F, 0);
  pair.b.f_ext         = Vec2(F, 0);
  add_pair(sim, pair);
  ParallelBondLaw bond;
  bond.modulus           = E;
  bond.stiffness_ratio   = 2.0;
  bond.radius_multiplier = 1.0;
  BondStrengths s;
  s.tensile_mean = s.shear_mean = 1e300;
  ASSERT_EQ(sim.install_bonds(bond, s, 2 * gap), 1);
  sim.cycle(20000);
  const Diagnostics &dg = sim.diagnostics();
  EXPECT_EQ(dg.contacts, 0);
  EXPECT_NEAR(dg.mean_contact_force, F, 1e-6 * F);
  EXPECT_LT(dg.unbalanced_ratio, 1e-6);
}

TEST(Grains, BondInsideAGrainBreaksAtTheFactoredStrength)
{
  // Pure tension (as ParallelBond.PureTensionBreaksAtTheTensileStrength): dF_n = kn A v dt
  // per step, failure when F_n / A reaches the bond's strength, n* = ceil(sigma A / inc).
  const double v = 6e-4, inc = kn * A * v * dt;
  const double factor = 3.0;
  // One grain over both balls: grains of 100 m are far larger than the pair; the centres
  // (+-0.2 m) are in one cell unless a boundary passes between them, which the assertion
  // rules out for this seed.
  Grains one;
  one.size            = 100.0;
  one.seed            = 4;
  one.strength_factor = factor;
  ASSERT_EQ(one.grain_of(Vec2(-R, 0)), one.grain_of(Vec2(R, 0)));
  const long   n_in = static_cast<long>(std::ceil(factor * sigma_c * A / inc));
  const Result in   = run(Vec2(v, 0), 0, 0, 2 * n_in, one);
  EXPECT_EQ(in.inside_grains, 1);
  EXPECT_LE(std::abs(in.steps - n_in), 1);
  // Grains of 0.1 m: the two centres, 0.4 m apart, are in different grains (a cell lies
  // within sqrt(2) 0.1 m of its seed, so no cell spans 0.4 m); the bond breaks at the drawn
  // strength.
  Grains small = one;
  small.size   = 0.1;
  ASSERT_NE(small.grain_of(Vec2(-R - gap / 2, 0)), small.grain_of(Vec2(R + gap / 2, 0)));
  const long   n_out = static_cast<long>(std::ceil(sigma_c * A / inc));
  const Result out   = run(Vec2(v, 0), 0, 0, 2 * n_in, small);
  EXPECT_EQ(out.inside_grains, 0);
  EXPECT_LE(std::abs(out.steps - n_out), 1);
}
