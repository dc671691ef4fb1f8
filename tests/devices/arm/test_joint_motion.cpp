// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/joint_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"

namespace phenoarm::devices {
namespace {

using core::kRadPerDeg;

TEST(JointMotion, LongMoveIsTrapezoidal) {
  // J1 90 deg at 100 %: v = 250 deg/s, a = 2500 deg/s^2 (ramp 0.1 s): T = 90/250 + 0.1 = 0.46 s.
  const JointMotion m({JointVector{}, JointVector{90 * kRadPerDeg, 0, 0, 0, 0, 0}}, 100);
  EXPECT_NEAR(m.duration(), 0.46, 1e-12);
  EXPECT_NEAR(m.at(m.duration() / 2)[0], 45 * kRadPerDeg, 1e-12);  // symmetric profile
  EXPECT_DOUBLE_EQ(m.at(-1)[0], 0.0);
  EXPECT_NEAR(m.at(10)[0], 90 * kRadPerDeg, 1e-15);
}

TEST(JointMotion, ShortMoveIsTriangular) {
  // J1 2 deg at 100 %: v^2/a = 25 deg > 2 deg, so T = 2 sqrt(d / a) = 2 sqrt(2/2500) s.
  const JointMotion m({JointVector{}, JointVector{2 * kRadPerDeg, 0, 0, 0, 0, 0}}, 100);
  EXPECT_NEAR(m.duration(), 2 * std::sqrt(2.0 / 2500.0), 1e-12);
}

TEST(JointMotion, OverrideSlowsAndSlowestJointRules) {
  // J2 (187 deg/s) moving 90 deg at 50 %: v = 93.5 deg/s, ramp 0.05 s: T = 90/93.5 + 0.05.
  // J6 moving 90 deg at 660 deg/s is faster, so J2 sets the time and both arrive together.
  const JointMotion m({JointVector{}, JointVector{0, 90 * kRadPerDeg, 0, 0, 0, 90 * kRadPerDeg}},
                      50);
  EXPECT_NEAR(m.duration(), 90.0 / 93.5 + 0.05, 1e-12);
  const JointVector mid = m.at(m.duration() / 2);
  EXPECT_NEAR(mid[1], mid[5], 1e-12);
}

TEST(JointMotion, MultiSamplePathPassesThroughItsSamples) {
  // An L-shaped path: J1 first, then J2; at the end of the J1 leg J2 has not moved.
  const JointVector a{}, b{0.5, 0, 0, 0, 0, 0}, c{0.5, 0.5, 0, 0, 0, 0};
  const JointMotion m({a, b, c}, 100);
  bool saw_corner = false;
  for (int k = 0; k <= 1000; ++k) {
    const JointVector q = m.at(m.duration() * k / 1000.0);
    if (q[1] > 1e-9) {
      EXPECT_NEAR(q[0], 0.5, 1e-9) << "J2 moves only after the J1 leg";
    }
    saw_corner = saw_corner || (std::fabs(q[0] - 0.5) < 1e-3 && q[1] < 1e-3);
  }
  EXPECT_TRUE(saw_corner);
}

}  // namespace
}  // namespace phenoarm::devices
