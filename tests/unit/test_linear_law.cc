// The linear contact law against its definition (REFERENCE.md 3).
#include <gtest/gtest.h>

#include "dem/contact/linear.h"

using cairn::dem::ContactKinematics;
using cairn::dem::LinearLaw;

TEST(LinearLaw, NormalForceIsStiffnessTimesOverlap)
{
  LinearLaw law;
  law.kn = 2e8;
  law.ks = 1e8;
  law.mu = 0.5;
  LinearLaw::State s;
  const auto       f = law.compute(ContactKinematics{1e-3, 0, 0, 1e-5}, s);
  EXPECT_DOUBLE_EQ(f.fn, 2e5);
  EXPECT_DOUBLE_EQ(f.fs, 0);
}

TEST(LinearLaw, ShearIsIncrementalAndCappedByCoulomb)
{
  LinearLaw law;
  law.kn = 1e8;
  law.ks = 1e8;
  law.mu = 0.5;
  LinearLaw::State s;
  const double     overlap = 1e-3; // F_n = 1e5 N, cap 5e4 N
  // Elastic: F_s = -k_s sum(du).
  for (int k = 0; k < 4; ++k)
    law.compute(ContactKinematics{overlap, 0, 1e-4, 1e-5}, s);
  EXPECT_NEAR(s.fs, -4e4, 1e-6);
  // Past the cap it slides at -mu F_n ...
  for (int k = 0; k < 10; ++k)
    law.compute(ContactKinematics{overlap, 0, 1e-4, 1e-5}, s);
  EXPECT_DOUBLE_EQ(s.fs, -5e4);
  // ... and reversing unloads elastically from the cap.
  const auto f = law.compute(ContactKinematics{overlap, 0, -2e-4, 1e-5}, s);
  EXPECT_NEAR(f.fs, -3e4, 1e-6);
  // Energy: 1/2 k_n u^2 + F_s^2 / (2 k_s).
  EXPECT_NEAR(law.stored_energy(ContactKinematics{overlap, 0, 0, 0}, s),
              0.5 * 1e8 * 1e-6 + 9e8 / 2e8,
              1e-9);
}

// Slip dissipation (hard case 5): a contact loaded past the Coulomb limit and then sheared at
// constant normal force dissipates mu F_n per metre of slip; the elastic steps dissipate none.
// Reference: the spring stores F_s^2/(2 k_s), so over a monotonic path the work put in,
// F-weighted, equals stored + slip work; at the cap every increment du beyond it is slip.
TEST(LinearLaw, SlipWorkIsFrictionTimesSlip)
{
  LinearLaw law;
  law.kn = 1e8;
  law.ks = 1e8;
  law.mu = 0.5;
  LinearLaw::State s;
  const double     overlap = 1e-3, du = 1e-4; // cap 5e4 N = k_s x 5e-4 m: 5 elastic steps
  double           slip = 0;
  for (int k = 0; k < 20; ++k)
    {
      const LinearLaw::State  before = s;
      const ContactKinematics kin{overlap, 0, du, 1e-5};
      law.compute(kin, s);
      const double w = law.slip_work(kin, before, s);
      if (k < 5)
        EXPECT_EQ(w, 0.0) << "step " << k;
      else
        EXPECT_NEAR(w, 5e4 * du, 1e-9 * 5e4 * du) << "step " << k;
      slip += w;
    }
  EXPECT_NEAR(slip, 15 * 5e4 * du, 1e-9 * slip);
}
