// Unit tests of the creep pieces the tunnel's hold uses (dem/creep.h): the drop that counts
// losses only, and a contact put at rest at its force (settle_contact). Hand-worked values;
// every tolerance is stated beside its check.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/creep.h"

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
