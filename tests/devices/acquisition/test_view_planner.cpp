// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/view_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "devices/arm/melfa_controller_sim.h"

namespace phenoarm::devices {
namespace {

using core::kRadPerDeg;

/// Where melfa-sim's arm stands at power-up: the plans below start from there.
JointVector powerUpJoints() {
  return MelfaSimOptions{}.start_joints;
}

/// The thesis's three views (-35, 0, 35 deg) at a distance and elevation.
sim::ViewArc arcAt(double distance_m, double elevation_deg) {
  sim::ViewArc arc;
  arc.azimuths_deg = {-35, 0, 35};
  arc.distance_m = distance_m;
  arc.elevation_deg = elevation_deg;
  return arc;
}

TEST(SpreadAzimuths, EvenlyOverTheSpanWithOneStraightOn) {
  EXPECT_EQ(spreadAzimuths(3), (std::vector<double>{-35, 0, 35}));  // the thesis's three views
  EXPECT_EQ(spreadAzimuths(1), (std::vector<double>{0}));
  EXPECT_EQ(spreadAzimuths(5), (std::vector<double>{-35, -17.5, 0, 17.5, 35}));
  EXPECT_TRUE(spreadAzimuths(0).empty());
}

TEST(ViewPlanner, DefaultPlanOfTheSimulatedStationIsReachable) {
  const StationConfig station = simulatedStationConfig();
  const sim::ViewArc arc;  // 0.7 m, 40 deg, -35 / -17.5 / 0 / 17.5 / 35
  const ViewPlan plan = planViews(station, arc, powerUpJoints());
  ASSERT_EQ(plan.views.size(), 5u);
  EXPECT_TRUE(plan.allReachable()) << plan.problems();
  const Eigen::Vector3d look_at =
      station.plant_base_base + Eigen::Vector3d(0, 0, arc.look_at_height_m);
  for (const PlannedView& v : plan.views) {
    ASSERT_TRUE(v.joints.has_value());
    // The chosen joints rebuild the flange target (allIkSolutions' own guarantee is 1e-9).
    EXPECT_LT((forwardKinematics(*v.joints).translation() - v.T_base_flange.translation()).norm(),
              1e-9);
    EXPECT_TRUE(checkJointLimits(*v.joints).ok());
    // Flange target and camera pose are tied by the calibration's mounting.
    const core::Pose camera = v.T_base_flange * station.calibration.T_flange_tof;
    EXPECT_LT((camera.translation() - v.T_base_tof.translation()).norm(), 1e-12);
    // The camera looks at the plant from the arc's distance: the look-at point lies on the
    // optical axis (+z of tof) 0.7 m out.
    const Eigen::Vector3d in_cam = v.T_base_tof.inverse() * look_at;
    EXPECT_NEAR(in_cam.z(), arc.distance_m, 1e-9);
    EXPECT_NEAR(in_cam.head<2>().norm(), 0, 1e-9);
    // Both bodies pass the station's safety check the arm driver applies before sending.
    EXPECT_TRUE(checkSafeTarget(station.safety, v.T_base_flange).ok());
  }
  // A second acquisition starts where the first ended (the left view). Swinging straight back
  // to the right view bows the camera in towards the plant, so it goes left to right instead.
  const ViewPlan back = planViews(station, arc, *plan.views.back().joints);
  EXPECT_FALSE(back.allReachable());
  EXPECT_TRUE(back.views[0].on_path) << back.problems();
  const ViewPlan again = planViewsNearestFirst(station, arc, *plan.views.back().joints);
  EXPECT_TRUE(again.allReachable()) << again.problems();
  EXPECT_EQ(again.views.front().azimuth_deg, 35);
  EXPECT_EQ(planViewsNearestFirst(station, arc, powerUpJoints()).views.front().azimuth_deg, -35);
}

TEST(ViewPlanner, ThesisGeometryReportsTheUnreachableViews) {
  // rv3sd-kinematics.md §6: with the thesis layout (plant table level with the arm base, plant
  // 0.8 m out, camera 0.8 m from it, 15 deg) the middle view's flange lies behind the arm base
  // and the side views' wrist centre outside the reach.
  sim::SceneParams thesis_scene;
  thesis_scene.table_height_m = 0.0;
  const ViewPlan plan =
      planViews(simulatedStationConfig(thesis_scene), arcAt(0.80, 15), powerUpJoints());
  ASSERT_EQ(plan.views.size(), 3u);
  EXPECT_FALSE(plan.allReachable());
  for (int side : {0, 2}) {
    const PlannedView& v = plan.views[side];
    EXPECT_FALSE(v.reachable()) << "view " << side;
    EXPECT_TRUE(v.problem == ViewProblem::OutOfReach || v.problem == ViewProblem::JointLimit)
        << v.reason;
    EXPECT_NE(v.reason.find("View " + std::to_string(side)), std::string::npos) << v.reason;
    EXPECT_NE(plan.problems().find(v.reason), std::string::npos);  // every one is listed
    EXPECT_FALSE(v.joints.has_value());
  }
  EXPECT_TRUE(plan.views[1].reachable()) << plan.views[1].reason;  // J1 turns round to it
  EXPECT_LT(plan.views[1].T_base_flange.translation().x(), 0);     // behind the base, as §6 found
}

TEST(ViewPlanner, PlanThroughTheKeepOutIsRefused) {
  // At 0.25 m and 40 deg the camera stands 0.19 m from the pot axis, inside the 0.41 m
  // keep-out cylinder of the simulated plant.
  const ViewPlan plan = planViews(simulatedStationConfig(), arcAt(0.25, 40), powerUpJoints());
  ASSERT_EQ(plan.views.size(), 3u);
  for (const PlannedView& v : plan.views) {
    EXPECT_EQ(v.problem, ViewProblem::KeepOut) << v.reason;
    EXPECT_FALSE(v.on_path);
    EXPECT_NE(v.reason.find("keep-out"), std::string::npos) << v.reason;
    EXPECT_FALSE(v.joints.has_value());
  }
}

TEST(ViewPlanner, CameraAboveTheWorkingVolumeIsASafetyBoxProblem) {
  // 1.2 m at 50 deg puts the camera 0.92 m above the look-at point (0.01 m with the table at
  // -0.40 m): above the 0.859 m top of the working volume, 0.77 m out from the plant.
  const ViewPlan plan = planViews(simulatedStationConfig(), arcAt(1.2, 50), powerUpJoints());
  ASSERT_FALSE(plan.views.empty());
  for (const PlannedView& v : plan.views) {
    EXPECT_EQ(v.problem, ViewProblem::SafetyBox) << v.reason;
    EXPECT_NE(v.reason.find("safe working volume on z"), std::string::npos) << v.reason;
  }
}

TEST(ViewPlanner, PathThroughTheKeepOutIsReportedOnThePath) {
  // The straight-on view, planned from a start pose that reaches over the plant: the view
  // itself is fine, but the joint path from there starts inside the keep-out.
  StationConfig station = simulatedStationConfig();
  sim::ViewArc arc;
  arc.azimuths_deg = {0};
  const ViewPlan fine = planViews(station, arc, powerUpJoints());
  ASSERT_TRUE(fine.allReachable()) << fine.problems();
  // Move the keep-out onto the start pose's flange, away from the view.
  const core::Pose start = forwardKinematics(powerUpJoints());
  station.safety.plant.centre_xy_m = start.translation().head<2>();
  station.safety.plant.radius_m = 0.02;
  const ViewPlan plan = planViews(station, arc, powerUpJoints());
  ASSERT_EQ(plan.views.size(), 1u);
  EXPECT_EQ(plan.views[0].problem, ViewProblem::KeepOut) << plan.views[0].reason;
  EXPECT_TRUE(plan.views[0].on_path);
  EXPECT_NE(plan.views[0].reason.find("joint path from the start pose"), std::string::npos)
      << plan.views[0].reason;
}

TEST(StationConfig, SimulatedStationSafetyMatchesItsCalibrationAndPlants) {
  const StationConfig s = simulatedStationConfig();
  EXPECT_TRUE(validateSafetyConfig(s.safety).ok());
  // The driver checks the camera where the calibration says it is mounted.
  EXPECT_TRUE(s.safety.T_flange_camera.isApprox(s.calibration.T_flange_tof));
  // The keep-out stands on the pot axis and covers the plant from the table up.
  EXPECT_NEAR((s.safety.plant.centre_xy_m - s.plant_base_base.head<2>()).norm(), 0, 1e-12);
  EXPECT_LE(s.safety.plant.z_min_m, s.workspace.table_height_m);
  EXPECT_GT(s.safety.plant.z_max_m, s.plant_base_base.z() + 0.61);  // plants grow to ~0.61 m
}

}  // namespace
}  // namespace phenoarm::devices
