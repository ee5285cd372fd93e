// A single contact bond (PFC's contact-bond model, dem/bond/contact_bond.h) between two
// touching balls under pure tension and pure shear: it carries tension and shear beyond the
// friction limit while intact, breaks at the analytic load in the right mode, and the pair is
// a plain contact afterwards (no tension; shear capped by friction). As in
// test_parallel_bond.cc the balls' motion is prescribed, so the load grows by a known
// increment per step and the break step is known in closed form: the load at failure lies
// within one increment (1e-6 of the strength; 1e-4 on several ranks, where the increments are
// 100 times coarser) of the strength.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "dem/error.h"
#include "dem/simulation.h"
#include "fixtures.h"

using namespace cairn::dem;
using namespace cairn::dem::test;

namespace
{
  constexpr double R = 0.2, u0 = 1e-5, sigma_c = 30e6, tau_c = 25e6, dt = 1e-5;
  constexpr double kn = 1e9, ks = 5e8, mu = 0.5;
  constexpr double A = 2 * R; // strength section, lambda = 1, unit thickness

  double
  coarse()
  {
    int size;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size > 1 ? 100.0 : 1.0;
  }

  struct BondRun
  {
    long        steps = -1; ///< increments applied when the bond broke
    BondFailure mode  = BondFailure::none;
    Vec2        f_before; ///< force on ball b in the step before the break
    Vec2        f_after;  ///< ... 5000 steps after it
  };

  /// Two balls overlapping by u0, bonded; b moves with vb, both spin with omega.
  BondRun
  run(const Vec2 &vb, double omega, long max_steps)
  {
    const LinearLaw law = linear_law(kn, ks, mu);
    Simulation      sim(MPI_COMM_WORLD, box(2), undamped(dt), law, law);
    BallPair        pair = ball_pair(R, -u0);
    pair.a.fixity = pair.b.fixity = dof_all;
    pair.a.omega = pair.b.omega = omega;
    pair.b.v                    = vb;
    add_pair(sim, pair);
    BondStrengths s;
    s.tensile_mean = sigma_c;
    s.shear_mean   = tau_c;
    EXPECT_EQ(sim.install_contact_bonds(1.0, s, 0.0), 1);
    EXPECT_TRUE(sim.contact_bonds());
    BondRun r;
    Vec2    last = Vec2::Zero();
    for (long k = 0; k < max_steps; ++k)
      {
        sim.cycle(1);
        if (sim.diagnostics().cracks_tension + sim.diagnostics().cracks_shear > 0)
          break;
        last = sim.contact_force(1);
      }
    r.f_before = last;
    sim.cycle(5000);
    r.f_after         = sim.contact_force(1);
    const auto cracks = sim.gather_cracks();
    int        rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    long buf[2] = {-1, 0};
    if (rank == 0 && cracks.size() == 1)
      {
        buf[0] = static_cast<long>(cracks[0].step) + 1;
        buf[1] = static_cast<long>(cracks[0].mode);
      }
    MPI_Bcast(buf, 2, MPI_LONG, 0, MPI_COMM_WORLD);
    r.steps = buf[0];
    r.mode  = static_cast<BondFailure>(buf[1]);
    return r;
  }
} // namespace

TEST(ContactBond, CarriesTensionAndBreaksAtTheNormalStrength)
{
  // F_n starts at kn u0 (the contact's force) and falls by kn v dt per step; failure when
  // -F_n = sigma_c A: n* = ceil((sigma_c A + kn u0) / (kn v dt)).
  const double  v   = 1e-3 * coarse();
  const double  inc = kn * v * dt;
  const long    n   = static_cast<long>(std::ceil((sigma_c * A + kn * u0) / inc));
  const BondRun r   = run(Vec2(v, 0), 0, 2 * n);
  EXPECT_EQ(r.mode, BondFailure::tension);
  EXPECT_LE(std::abs(r.steps - n), 1);
  EXPECT_LT(std::abs((r.steps * inc - kn * u0) / (sigma_c * A) - 1), 1e-6 * coarse());
  // The step before: the balls are apart and b is pulled back towards a with about sigma_c A.
  EXPECT_LT(r.f_before.x(), -0.99 * sigma_c * A);
  // After the break the pair is a contact of separated balls: no force at all.
  EXPECT_EQ(r.f_after.x(), 0.0);
  EXPECT_EQ(r.f_after.y(), 0.0);
}

TEST(ContactBond, CarriesShearBeyondFrictionAndBreaksAtTheShearStrength)
{
  // Both balls spin the same way: du_s = -omega (d_a + d_b) dt with d_a + d_b = 2 R - u0,
  // the overlap stays u0. F_s grows by ks omega (2 R - u0) dt per step, far beyond
  // mu kn u0 = 5e3 N (no slip while bonded); failure when |F_s| = tau_c A.
  const double  w   = 1e-3 * coarse();
  const double  inc = ks * w * (2 * R - u0) * dt;
  const long    n   = static_cast<long>(std::ceil(tau_c * A / inc));
  const BondRun r   = run(Vec2::Zero(), w, 2 * n);
  EXPECT_EQ(r.mode, BondFailure::shear);
  EXPECT_LE(std::abs(r.steps - n), 1);
  EXPECT_LT(std::abs(r.steps * inc / (tau_c * A) - 1), 1e-6 * coarse());
  EXPECT_GT(std::abs(r.f_before.y()), 0.99 * tau_c * A);
  EXPECT_GT(tau_c * A, 1000 * mu * kn * u0);
  // A plain contact again, from zero shear force: 5000 steps later (2.5 times the steps to
  // reach it) the shear force is capped at mu F_n (to rounding), the normal force is the
  // overlap's.
  EXPECT_NEAR(std::abs(r.f_after.y()), mu * kn * u0, 1e-9 * mu * kn * u0);
  EXPECT_NEAR(r.f_after.x(), kn * u0, 1e-9 * kn * u0);
}

TEST(ContactBond, NeedsTheLinearContactLaw)
{
  const KelvinParameters k{1e8, 1e8, 1e6};
  const KelvinLaw        law(k, k, mu, ViscoelasticIntegrator::exponential);
  Simulation             sim(MPI_COMM_WORLD, box(2), undamped(dt), law, law);
  add_pair(sim, ball_pair(R, 0)); // touching
  BondStrengths s;
  try
    {
      sim.install_contact_bonds(1.0, s, 0.0);
      FAIL() << "no error";
    }
  catch (const cairn::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Contact/model"), std::string::npos) << e.what();
    }
}
