// The in-situ installation (coupling/in_situ.h) on a bonded hexagonal lattice (REFERENCE.md
// 3.3: its 2D Lame constants in closed form; contact and bond springs kn = ks here, so
// lambda = 0 and C = 2 mu I): the zone is strained to sigma0 starting from constants 30 % too
// soft, so the iteration must correct the strain with the constants it measures. The strain
// it ends with must be the Lame relation's eps = C^-1 sigma0, and the constants it measured
// the closed form. Tolerance: the installation tolerance (0.5 %), plus the Love-Weber average
// over a disc that cuts the lattice's rows (a contact point within L/2 of the circle counts
// wholly in or out: at most L / r_meas = 3.6 % of the contacts), plus 2 |eps| (the closed
// form is linear in the strain): 4.2 %. A first guess left uncorrected would be 30 % off.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "coupling/in_situ.h"
#include "lattice.h"

using namespace cairn;
using namespace cairn::coupling;

TEST(InSitu, StrainOfTheLatticeIsTheLameRelations)
{
  constexpr double  r_pack = 4.0, r_in = 3.0, r_meas = 2.8, tolerance = 5e-3;
  test::Lattice     lattice(r_pack, true);
  const Lame        exact = test::Lattice::lame(true);
  OverlapParameters op;
  op.r_inner = r_in;
  op.r_outer = r_pack - 0.2;
  op.penalty = test::Lattice::pair_normal_stiffness(); // penalty factor 1, as the tunnel's
  OverlapCoupling cpl(*lattice.sim, op);
  RelaxControl    rc;
  rc.interval         = 100;
  rc.max_steps        = 50000;
  rc.ratio_tolerance  = 1e-4;
  rc.anchor_tolerance = 1e-7;
  rc.coarse_every     = 0;
  CoupledZone zone{*lattice.sim, cpl, rc, {}};

  const Mat2  sigma0 = in_situ_stress(20e6, 10e6, 30);
  InSituState state;
  state.lame.lambda      = 0.7 * exact.lambda;
  state.lame.mu          = 0.7 * exact.mu;
  const Mat2 sigma_start = ring_stress(*lattice.sim, r_meas); // zero: touching, unloaded
  state.sigma            = sigma_start;
  int iterations         = 0;
  install_in_situ(zone,
                  {sigma0, r_meas, tolerance},
                  sigma_start,
                  state,
                  [&](const InSituIteration &) { ++iterations; });
  EXPECT_GT(iterations, 1); // the soft guess needed a correction
  EXPECT_LT(relative_error(state.sigma, sigma0), tolerance);

  const Mat2   eps_exact = exact.strain(sigma0);
  const double bound     = tolerance + 2 * test::Lattice::R / r_meas + 2 * eps_exact.norm();
  EXPECT_LT(relative_error(state.eps, eps_exact), bound);
  EXPECT_NEAR(state.lame.mu, exact.mu, bound * exact.mu);
  EXPECT_NEAR(state.lame.lambda + state.lame.mu, exact.lambda + exact.mu, bound * exact.mu);
  // The ties' reference follows the installed strain.
  EXPECT_EQ((cpl.reference_strain() - state.eps).norm(), 0.0);
}
