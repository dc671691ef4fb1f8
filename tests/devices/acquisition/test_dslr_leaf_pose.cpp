// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/dslr_leaf_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "core/units.h"
#include "devices/arm/melfa_controller_sim.h"

namespace phenoarm::devices {
namespace {

/// A flat, level leaf frame (normal up, x = +y of base) centred at `centre`, built through
/// leafTargetFrame from a midrib along +x arched upwards.
LeafTargetFrame levelLeaf(const Eigen::Vector3d& centre) {
  core::LeafTraits leaf;
  leaf.index = 5;
  for (int i = 0; i <= 10; ++i) {
    const double s = -0.1 + 0.02 * i;  // 0.2 m midrib, symmetric about the centre
    leaf.skeleton_base.push_back(centre + Eigen::Vector3d(s, 0, 0.02 * (1 - 100 * s * s)));
  }
  leaf.center_normal_base = Eigen::Vector3d::UnitZ();
  LeafFrameOptions centred;  // the plain skeleton midpoint: no end-bias correction
  centred.base_overshoot_m = 0;
  centred.tip_shortfall_m = 0;
  auto f = leafTargetFrame(leaf, centred);
  EXPECT_TRUE(f) << f.error().message;
  return *f;
}

JointVector powerUpJoints() { return MelfaSimOptions{}.start_joints; }

TEST(DslrLeafPose, DefaultMountingIsTheThesisDimensionMethod) {
  const core::Pose T = DslrPoseOptions{}.T_flange_dslr;
  EXPECT_TRUE(T.linear().isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_LT((T.translation() - Eigen::Vector3d(0.005213, 0.011129, 0.106025)).norm(), 1e-12);
}

TEST(DslrLeafPose, OpticalAxisAgainstTheNormalAtTheStandOff) {
  // A tilted leaf: normal 30 deg from vertical.
  LeafTargetFrame leaf;
  leaf.T_base_leaf = Eigen::AngleAxisd(30 * core::kRadPerDeg, Eigen::Vector3d::UnitY());
  leaf.T_base_leaf.translation() = Eigen::Vector3d(0.5, 0.1, 0.05);
  const Eigen::Vector3d n = leaf.normal();
  const core::Pose T = dslrPoseAtLeaf(leaf, 0.2);
  EXPECT_NEAR(T.linear().col(2).dot(n), -1.0, 1e-12);  // anti-parallel
  const Eigen::Vector3d offset = T.translation() - leaf.center();
  EXPECT_NEAR(offset.norm(), 0.2, 1e-12);
  EXPECT_NEAR(offset.dot(n), 0.2, 1e-12);  // out along the normal, on the upper side
  EXPECT_LT((T.linear().col(0) - leaf.T_base_leaf.linear().col(0)).norm(), 1e-12);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  // The optical axis meets the leaf centre: centre = camera + 0.2 * z.
  EXPECT_LT((T.translation() + 0.2 * T.linear().col(2) - leaf.center()).norm(), 1e-12);

  // Rolled 90 deg about the normal, image x goes to the leaf's y; the axis is unchanged.
  const core::Pose R90 = dslrPoseAtLeaf(leaf, 0.2, 90 * core::kRadPerDeg);
  EXPECT_LT((R90.linear().col(0) - leaf.T_base_leaf.linear().col(1)).norm(), 1e-12);
  EXPECT_LT((R90.linear().col(2) - T.linear().col(2)).norm(), 1e-12);
}

TEST(DslrLeafPose, TiltedPoseStillAimsAtTheCentreFromTheGivenSide) {
  LeafTargetFrame leaf;  // level, normal up, at x = 0.8
  leaf.T_base_leaf.translation() = Eigen::Vector3d(0.8, 0.0, -0.1);
  const Eigen::Vector3d towards(0, 0, 0.6);  // above the arm base
  const auto T = dslrPoseAtLeafTilted(leaf, 0.2, 0, 30 * core::kRadPerDeg, towards);
  ASSERT_TRUE(T);
  const Eigen::Vector3d axis = T->linear().col(2);
  EXPECT_NEAR(std::acos(-axis.dot(leaf.normal())) * core::kDegPerRad, 30, 1e-9);
  EXPECT_LT((T->translation() + 0.2 * axis - leaf.center()).norm(), 1e-12);  // aimed at it
  // Moved towards the arm (-x) by 0.2 sin 30 = 0.1 m, up by 0.2 cos 30.
  EXPECT_NEAR(T->translation().x(), 0.8 - 0.1, 1e-12);
  EXPECT_NEAR(T->translation().z(), -0.1 + 0.2 * std::cos(30 * core::kRadPerDeg), 1e-12);
  EXPECT_NEAR(T->linear().determinant(), 1.0, 1e-12);
  // No tilt: the untilted pose; a point on the normal gives no direction to tilt in.
  EXPECT_TRUE(dslrPoseAtLeafTilted(leaf, 0.2, 0, 0, towards)->isApprox(dslrPoseAtLeaf(leaf, 0.2)));
  EXPECT_FALSE(dslrPoseAtLeafTilted(leaf, 0.2, 0, 0.1, Eigen::Vector3d(0.8, 0, 1)));
}

TEST(DslrLeafPose, ReachableLeafGivesTheNominalPoseAndItsJoints) {
  // A leaf in front of the arm, away from the pot, with the keep-out moved off it: the
  // camera 200 mm above at z = 0.2 and the flange 106 mm above that lie well inside the
  // working volume.
  const StationConfig station = simulatedStationConfig();
  DslrPoseOptions o;
  o.keep_out = KeepOutCylinder{};  // radius 0: no keep-out
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(0.45, 0.0, 0.0));
  const DslrLeafPose p = planDslrLeafPose(station, leaf, powerUpJoints(), o);
  ASSERT_TRUE(p.reachable()) << p.reason;
  EXPECT_EQ(p.poses_tried, 1);  // the nominal pose
  EXPECT_DOUBLE_EQ(p.standoff_m, 0.2);
  EXPECT_DOUBLE_EQ(p.roll_deg, 0);
  ASSERT_TRUE(p.joints);
  EXPECT_TRUE(forwardKinematics(*p.joints).isApprox(p.T_base_flange, 1e-9));
  EXPECT_TRUE((p.T_base_flange * o.T_flange_dslr).isApprox(p.T_base_dslr, 1e-12));
  EXPECT_TRUE(p.reason.empty());
}

TEST(DslrLeafPose, UpperLeafOfThePottedPlantIsReachableOrSaysWhy) {
  // An upper leaf over the pot (x = 0.8, soil at z = -0.26): the station's plant keep-out
  // (radius 0.41 m to 0.9 m high) contains every camera pose above it, so a refusal must
  // say which check failed.
  const StationConfig station = simulatedStationConfig();
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(0.75, 0.05, -0.1));
  const DslrLeafPose p = planDslrLeafPose(station, leaf, powerUpJoints());
  if (p.reachable()) {
    ASSERT_TRUE(p.joints);
    EXPECT_TRUE(forwardKinematics(*p.joints).isApprox(p.T_base_flange, 1e-9));
    EXPECT_GE(p.standoff_m, 0.18 - 1e-12);
    EXPECT_LE(p.standoff_m, 0.25 + 1e-12);
  } else {
    EXPECT_NE(p.reason.find("No DSLR pose"), std::string::npos) << p.reason;
    EXPECT_NE(p.reason.find(viewProblemName(p.problem)), std::string::npos) << p.reason;
    std::cout << "upper leaf: " << p.reason << "\n";
  }
  // Without the plant-wide keep-out (a leaf approach needs a tighter one), only the arm's
  // own limits remain: again a pose with its joints, or a reason.
  DslrPoseOptions o;
  o.keep_out = KeepOutCylinder{};
  const DslrLeafPose free = planDslrLeafPose(station, leaf, powerUpJoints(), o);
  if (free.reachable()) {
    ASSERT_TRUE(free.joints);
    EXPECT_TRUE(forwardKinematics(*free.joints).isApprox(free.T_base_flange, 1e-9));
    std::cout << "upper leaf, no keep-out: reachable at " << free.standoff_m * 1e3 << " mm, roll "
              << free.roll_deg << " deg after " << free.poses_tried << " poses\n";
  } else {
    EXPECT_NE(free.reason.find(viewProblemName(free.problem)), std::string::npos) << free.reason;
    std::cout << "upper leaf, no keep-out: " << free.reason << "\n";
  }
}

TEST(DslrLeafPose, TargetTwoMetresAwayIsUnreachableWithAReason) {
  const StationConfig station = simulatedStationConfig();
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(2.0, 0.0, 0.1));
  const DslrLeafPose p = planDslrLeafPose(station, leaf, powerUpJoints());
  EXPECT_FALSE(p.reachable());
  // Every pose tried: stand-offs 200, 190, 210, 180, 220, 230, 240, 250 mm (8) times the
  // rolls 0, +-30 .. +-150, 180 deg (12).
  EXPECT_EQ(p.poses_tried, 96);
  EXPECT_NE(p.reason.find("96 poses tried"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find(viewProblemName(p.problem)), std::string::npos) << p.reason;
  // x = 2 m lies beyond the working volume (x <= 642 mm): refused by the safety box before IK.
  EXPECT_EQ(p.problem, ViewProblem::SafetyBox) << p.reason;
}

}  // namespace
}  // namespace phenoarm::devices
