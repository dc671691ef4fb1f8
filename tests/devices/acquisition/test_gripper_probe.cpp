// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/gripper_probe.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/units.h"
#include "devices/arm/melfa_controller_sim.h"
#include "tests/devices/acquisition/probe_fixtures.h"

namespace phenoarm::devices {
namespace {

using testing_probe::levelLeaf;
using testing_probe::powerUpJoints;
using testing_probe::probingStation;

TEST(GripperProbe, SimulatedMountingIs150MmAlongTheFlangeAxis) {
  // The value sim::simulatedCalibration records in every simulated session.
  const core::Pose T = simulatedFlangeGripper();
  EXPECT_TRUE(T.linear().isIdentity(1e-15));
  EXPECT_LT((T.translation() - Eigen::Vector3d(0, 0, 0.150)).norm(), 1e-15);
}

TEST(GripperProbe, EquationThreeSevenPutsTheGripperFrameWhereAsked) {
  // Any rigid mounting: flange * T_flange_gripper must give back the gripper frame.
  core::Pose T_flange_gripper(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  T_flange_gripper.translation() = Eigen::Vector3d(0.01, -0.02, 0.14);
  core::Pose T_base_gripper(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0, 1, 1).normalized()));
  T_base_gripper.translation() = Eigen::Vector3d(0.4, 0.1, -0.1);
  const core::Pose T_base_flange = flangeForGripper(T_base_gripper, T_flange_gripper);
  EXPECT_TRUE((T_base_flange * T_flange_gripper).isApprox(T_base_gripper, 1e-12));
}

TEST(GripperProbe, TcpLandsOnTheLeafCentreAndApproachesAlongTheNormal) {
  const StationConfig station = probingStation();
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(0.40, 0.10, -0.10));
  const GripperProbeOptions o;
  const GripperProbePlan p = planGripperProbe(station, leaf, 3, powerUpJoints(), o);
  ASSERT_TRUE(p.reachable()) << p.reason;
  EXPECT_EQ(p.leaf_index, 3);
  EXPECT_EQ(p.tilt_deg, 0);  // along the normal itself
  EXPECT_TRUE(p.reason.empty());
  const Eigen::Vector3d n = leaf.normal();

  // Touch: the TCP on the centre, tool z into the leaf.
  const core::Pose touch = p.T_base_flange_touch * o.T_flange_gripper;
  EXPECT_LT((touch.translation() - leaf.center()).norm(), 1e-12);
  EXPECT_NEAR(touch.linear().col(2).dot(n), -1.0, 1e-12);
  EXPECT_TRUE(touch.isApprox(p.T_base_gripper, 1e-12));
  // With the 150 mm mounting along z, the flange stands 150 mm out along the normal.
  EXPECT_LT((p.T_base_flange_touch.translation() - (leaf.center() + 0.150 * n)).norm(), 1e-12);

  // Approach and retreat: the same orientation, offset only along the normal.
  for (const auto& [T_flange, d] : {std::pair{p.T_base_flange_approach, o.approach_m},
                                    std::pair{p.T_base_flange_retreat, o.retreat_m}}) {
    const core::Pose g = T_flange * o.T_flange_gripper;
    EXPECT_LT((g.translation() - (leaf.center() + d * n)).norm(), 1e-12);
    EXPECT_TRUE(g.linear().isApprox(touch.linear(), 1e-12));
  }

  // The joints the plan found really reach each target.
  ASSERT_TRUE(p.approach_joints && p.touch_joints && p.retreat_joints);
  EXPECT_TRUE(forwardKinematics(*p.approach_joints).isApprox(p.T_base_flange_approach, 1e-9));
  EXPECT_TRUE(forwardKinematics(*p.touch_joints).isApprox(p.T_base_flange_touch, 1e-9));
  EXPECT_TRUE(forwardKinematics(*p.retreat_joints).isApprox(p.T_base_flange_retreat, 1e-9));
  // A straight move keeps the structure flags (the controller refuses MVS across branches).
  EXPECT_TRUE(configurationOf(*p.touch_joints).sameBranch(configurationOf(*p.approach_joints)));
}

TEST(GripperProbe, TiltedLeafIsApproachedAlongItsOwnNormal) {
  // A leaf whose normal leans 35 deg towards the arm: the approach comes from that side.
  const StationConfig station = probingStation();
  LeafTargetFrame leaf;
  leaf.T_base_leaf = Eigen::AngleAxisd(-35 * core::kRadPerDeg, Eigen::Vector3d::UnitY());
  leaf.T_base_leaf.translation() = Eigen::Vector3d(0.42, -0.08, -0.05);
  const GripperProbeOptions o;
  const GripperProbePlan p = planGripperProbe(station, leaf, 2, powerUpJoints(), o);
  ASSERT_TRUE(p.reachable()) << p.reason;
  EXPECT_EQ(p.tilt_deg, 0);
  const Eigen::Vector3d approach_tcp =
      (p.T_base_flange_approach * o.T_flange_gripper).translation();
  const Eigen::Vector3d dir = (approach_tcp - leaf.center()).normalized();
  EXPECT_NEAR(dir.dot(leaf.normal()), 1.0, 1e-12);
  EXPECT_LT(leaf.normal().x(), 0);  // leaning towards the arm, as built
}

TEST(GripperProbe, FarLeafIsRefusedWithAMessageNamingTheLeaf) {
  const StationConfig station = probingStation();
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(2.0, 0.0, 0.1));
  const GripperProbePlan p = planGripperProbe(station, leaf, 4, powerUpJoints());
  EXPECT_FALSE(p.reachable());
  // Rolls 0, +-30 .. +-150 and 180 deg (12) for the normal and for 2 tilts (15, 30 deg) in 8
  // directions each (17), from both sides: 12 * 17 * 2.
  EXPECT_EQ(p.poses_tried, 408);
  EXPECT_NE(p.reason.find("Leaf 4 cannot be probed"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find("(2000, 0, 120) mm"), std::string::npos) << p.reason;
  // x = 2 m lies beyond the working volume (x <= 642 mm): refused by the box before IK.
  EXPECT_EQ(p.problem, ViewProblem::SafetyBox);
  EXPECT_NE(p.reason.find("safety box"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find("at the approach pose"), std::string::npos) << p.reason;
  EXPECT_FALSE(p.touch_joints);
}

TEST(GripperProbe, ScanStationPlantIsBeyondTheGrippersReach) {
  // The acquisition station's pot stands 0.8 m out: a level leaf over it puts the flange at
  // x = 0.8 m, outside the working volume (x <= 642 mm) and 0.6 m from J2 (reach 547 mm).
  const StationConfig station = simulatedStationConfig();
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(0.78, 0.10, -0.10));
  const GripperProbePlan p = planGripperProbe(station, leaf, 1, powerUpJoints());
  EXPECT_FALSE(p.reachable());
  EXPECT_EQ(p.problem, ViewProblem::SafetyBox) << p.reason;
}

TEST(GripperProbe, LeafAgainstTheStemIsKeptOutAlongTheNormal) {
  // Centre 40 mm from the pot axis: the flange sphere (50 mm) above it would reach into the
  // stem keep-out (20 mm), whatever the roll.
  const StationConfig station = probingStation();
  const Eigen::Vector2d axis = station.plant_base_base.head<2>();
  const LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(axis.x() - 0.04, axis.y(), -0.10));
  GripperProbeOptions strict;
  strict.max_tilt_deg = 0;
  strict.allow_underside = false;
  const GripperProbePlan p = planGripperProbe(station, leaf, 2, powerUpJoints(), strict);
  EXPECT_FALSE(p.reachable());
  EXPECT_EQ(p.problem, ViewProblem::KeepOut) << p.reason;
  EXPECT_EQ(p.poses_tried, 12);  // the rolls only
  EXPECT_NE(p.reason.find("keep-out"), std::string::npos) << p.reason;
  EXPECT_EQ(p.reason.find("the camera"), std::string::npos) << p.reason;  // it is the gripper

  // Tilted 15 deg towards the arm (away from the stem, which stands beyond the leaf), the
  // flange moves 150 mm * sin 15 = 39 mm further from the axis: 79 mm, outside the keep-out
  // (20 + 50 mm), so the first tilt in the arm's direction is taken.
  const GripperProbePlan t = planGripperProbe(station, leaf, 2, powerUpJoints());
  ASSERT_TRUE(t.reachable()) << t.reason;
  EXPECT_DOUBLE_EQ(t.tilt_deg, 15);
  EXPECT_DOUBLE_EQ(t.tilt_azimuth_deg, 0);
  EXPECT_FALSE(t.underside);  // the upper side's tilts come first
  EXPECT_NEAR(t.approach_dir.dot(leaf.normal()), std::cos(15 * core::kRadPerDeg), 1e-12);
  EXPECT_LT(t.approach_dir.x(), 0);  // towards the arm
  const GripperProbeOptions o;
  const core::Pose touch = t.T_base_flange_touch * o.T_flange_gripper;
  EXPECT_LT((touch.translation() - leaf.center()).norm(), 1e-12);  // still on the centre
  EXPECT_NEAR(touch.linear().col(2).dot(t.approach_dir), -1.0, 1e-12);
  const core::Pose approach = t.T_base_flange_approach * o.T_flange_gripper;
  EXPECT_LT((approach.translation() - (leaf.center() + o.approach_m * t.approach_dir)).norm(),
            1e-12);
}

TEST(GripperProbe, KeepOutFollowsTheMeasuredStemAndHeight) {
  const StationConfig station = probingStation();
  core::PlantTraits t;
  t.stem_diameter_m = 0.016;
  t.plant_height_m = 0.45;
  t.soil_height_m = -0.26;
  const KeepOutCylinder k = probeKeepOut(station, t);
  EXPECT_NEAR(k.radius_m, 0.008 + 0.010, 1e-12);        // stem radius plus the 10 mm margin
  EXPECT_NEAR(k.z_max_m, -0.26 + 0.45 + 0.020, 1e-12);  // 20 mm above the highest point
  EXPECT_EQ(k.centre_xy_m, station.safety.plant.centre_xy_m);
  EXPECT_EQ(k.z_min_m, station.safety.plant.z_min_m);
  // Unmeasured: the default stem radius, the station's height.
  const KeepOutCylinder u = probeKeepOut(station, core::PlantTraits{});
  EXPECT_EQ(u.radius_m, kProbeDefaultStemKeepOutRadiusM);
  EXPECT_EQ(u.z_max_m, station.safety.plant.z_max_m);
}

TEST(GripperProbe, SafetyConfigHasTheGripperAsSecondBodyAndTheSoilAsFloor) {
  const StationConfig station = probingStation();
  GripperProbeOptions o;
  const SafetyConfig s = probeSafetyConfig(station, o);
  EXPECT_TRUE(s.T_flange_camera.matrix() == o.T_flange_gripper.matrix());
  EXPECT_EQ(s.camera_clearance_m, o.gripper_clearance_m);
  EXPECT_EQ(s.flange_box.min_m.z(), station.plant_base_base.z());
  EXPECT_EQ(s.camera_box.min_m.z(), station.plant_base_base.z());
  EXPECT_EQ(s.plant.radius_m, kProbeDefaultStemKeepOutRadiusM);
  EXPECT_TRUE(validateSafetyConfig(s).ok());
}

}  // namespace
}  // namespace phenoarm::devices
