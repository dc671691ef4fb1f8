// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/rv3sd_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "core/units.h"

namespace phenoarm::devices {
namespace {

using core::kRadPerDeg;

TEST(Rv3sdKinematics, ZeroPoseFromTheDoc) {
  // rv3sd-kinematics.md §1: at q = 0 the flange is at (450, 0, 730) mm, tool z along base +X.
  const core::Pose T = forwardKinematics({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(T.translation().x(), 0.450, 1e-12);
  EXPECT_NEAR(T.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(T.translation().z(), 0.730, 1e-12);
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  // q = 0 is the default R/A/N configuration (FL1 = 7) of the OPEN example.
  EXPECT_EQ(configurationOf({0, 0, 0, 0, 0, 0}).fl1(), 7);
}

TEST(Rv3sdKinematics, WristCentreAtTheZeroPoseSolvesBackToZero) {
  // §1: q = 0 puts the wrist centre at (365, 0, 730) mm and the flange 85 mm further along +X.
  // A flange pose there with a tilted wrist (q5 = 30 deg, off the singularity) solves back.
  const JointVector q{0, 0, 0, 0, 30 * kRadPerDeg, 0};
  const core::Pose T = forwardKinematics(q);
  const Eigen::Vector3d W = T.translation() - 0.085 * T.linear().col(2);
  EXPECT_TRUE(W.isApprox(Eigen::Vector3d(0.365, 0, 0.730), 1e-12));
  auto back = inverseKinematics(T, ArmConfiguration::fromFlags(7, 0));
  ASSERT_TRUE(back.ok()) << back.error().message;
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR((*back)[i], q[i], 1e-9) << i;
}

TEST(Rv3sdKinematics, J1AndJ2RotateTheZeroPoseAsDescribed) {
  // J1 = +90 deg turns the arm about base z: (450, 0, 730) -> (0, 450, 730).
  const core::Pose T1 = forwardKinematics({90 * kRadPerDeg, 0, 0, 0, 0, 0});
  EXPECT_TRUE(T1.translation().isApprox(Eigen::Vector3d(0, 0.450, 0.730), 1e-12));
  // J2 = +90 deg tilts everything past J2 (95, 0, 350) forward by 90 deg: the J2-to-flange
  // vector (355, 0, 380) becomes (380, 0, -355), flange at (475, 0, -5), tool z pointing down.
  const core::Pose T2 = forwardKinematics({0, 90 * kRadPerDeg, 0, 0, 0, 0});
  EXPECT_NEAR(T2.translation().x(), 0.475, 1e-12);
  EXPECT_NEAR(T2.translation().z(), -0.005, 1e-12);
  EXPECT_TRUE(T2.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(Rv3sdKinematics, RoundTripOverRandomJointSets) {
  // Random joint vectors inside the limits: IK with the generating flags must give back a
  // pose equal to FK (and the same joints, since that branch is unique off singularities).
  std::mt19937 rng(20261217);
  const JointLimits& l = rv3sdJointLimits();
  int tested = 0;
  for (int n = 0; n < 3000; ++n) {
    JointVector q{};
    for (std::size_t i = 0; i < 6; ++i)
      q[i] = std::uniform_real_distribution<double>(l.min_rad[i], l.max_rad[i])(rng);
    if (std::fabs(q[4]) < 1e-3) continue;  // wrist singularity: q4, q6 not unique
    const core::Pose T = forwardKinematics(q);
    const ArmConfiguration cfg = configurationOf(q);
    const IkSolution s = solveIk(T, cfg);
    ASSERT_TRUE(s.ok()) << n << ": " << s.message;
    EXPECT_TRUE(forwardKinematics(s.q).isApprox(T, 1e-9)) << n;
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_NEAR(s.q[i], q[i], 1e-7) << "joint " << i << " n " << n;
    ++tested;
  }
  EXPECT_GT(tested, 2900);
}

TEST(Rv3sdKinematics, AllSolutionsReproduceThePose) {
  const JointVector q{0.3, 0.4, 0.5, 0.2, 0.7, -0.4};
  const core::Pose T = forwardKinematics(q);
  const auto sols = allIkSolutions(T);
  ASSERT_FALSE(sols.empty());
  bool found = false;
  for (const auto& s : sols) {
    EXPECT_TRUE(forwardKinematics(s).isApprox(T, 1e-9));
    EXPECT_TRUE(checkJointLimits(s).ok());
    bool same = true;
    for (std::size_t i = 0; i < 6; ++i) same = same && std::fabs(s[i] - q[i]) < 1e-7;
    found = found || same;
  }
  EXPECT_TRUE(found) << "the generating configuration must be among the solutions";
}

TEST(Rv3sdKinematics, JointLimitViolationIsRefused) {
  // J2 = 140 deg is past its +135 deg limit; the branch still solves, so the reason is the limit.
  const JointVector q{0, 140 * kRadPerDeg, 0, 0, 0.5, 0};
  const IkSolution s = solveIk(forwardKinematics(q), configurationOf(q));
  EXPECT_EQ(s.failure, IkFailure::JointLimit);
  EXPECT_NE(s.message.find("J2"), std::string::npos) << s.message;
  EXPECT_FALSE(checkJointLimits(q).ok());
  EXPECT_TRUE(checkJointLimits({0, 135 * kRadPerDeg, 0, 0, 0, 0}).ok());  // at the limit is fine
}

TEST(Rv3sdKinematics, OutOfReachIsUnreachable) {
  // 2 m is far beyond the ~642 mm + 85 mm stretch of §4.
  core::Pose T = forwardKinematics({0, 0, 0, 0, 0, 0});
  T.translation() = Eigen::Vector3d(2.0, 0, 0.5);
  const IkSolution s = solveIk(T, ArmConfiguration{});
  EXPECT_EQ(s.failure, IkFailure::Unreachable);
  EXPECT_FALSE(inverseKinematics(T, ArmConfiguration{}).ok());
  EXPECT_TRUE(allIkSolutions(T).empty());
}

TEST(Rv3sdKinematics, FlagsRoundTripIncludingNegativeTurns) {
  ArmConfiguration c;
  c.right = false;
  c.non_flip = false;
  c.turns[5] = -1;
  const ArmConfiguration back = ArmConfiguration::fromFlags(c.fl1(), c.fl2());
  EXPECT_EQ(c.fl1(), 2);  // only Above (0x02) set
  EXPECT_FALSE(back.right);
  EXPECT_TRUE(back.above);
  EXPECT_FALSE(back.non_flip);
  EXPECT_EQ(back.turns[5], -1);
  EXPECT_EQ(back.turns[0], 0);
  // J6 = 270 deg is -90 deg plus one turn.
  EXPECT_EQ(configurationOf({0, 0, 0, 0, 0.5, 270 * kRadPerDeg}).turns[5], 1);
}

TEST(Rv3sdKinematics, WrongFlagsForTheWristSingularityAreReported) {
  // q5 = 0 is singular: only NonFlip is produced, so Flip is "no such configuration".
  const core::Pose T = forwardKinematics({0.2, 0.1, 0.3, 0, 0, 0});
  ArmConfiguration flip;
  flip.non_flip = false;
  EXPECT_EQ(solveIk(T, flip).failure, IkFailure::NoSuchConfiguration);
  EXPECT_TRUE(solveIk(T, ArmConfiguration{}).ok());
}

}  // namespace
}  // namespace phenoarm::devices
