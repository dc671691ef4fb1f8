// SPDX-License-Identifier: GPL-3.0-or-later
// The shared calibration run's pure steps: the plan and its pose-set check, the route the arm
// takes from its power-up joints, and the advice when no view shows the board. (The whole run
// through the arm is tested by tests/app/test_cli_calibrate*.sh and the wizard's tests.)
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "calibration/calibration_session.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/melfa_controller_sim.h"

namespace phenoarm::calib {
namespace {

TEST(CalibrationSession, TwelveViewsPlanAndAreAllReachableFromPowerUp) {
  CalibrationSessionParams params;
  params.views = 12;
  const CalibrationPlan plan = planCalibration(params);
  ASSERT_EQ(plan.T_base_camera.size(), 12u);
  ASSERT_EQ(plan.T_base_flange.size(), 12u);
  EXPECT_TRUE(plan.pose_check) << plan.pose_check.error().message;
  // Flange targets are the camera poses through the mounting in force.
  EXPECT_TRUE((plan.T_base_flange[3] * plan.nominal)
                  .isApprox(plan.T_base_camera[3], 1e-12));
  // The board place was chosen so that every view is reachable (sim_board_dslr.h).
  devices::SafetyConfig safety = devices::simulatedStationConfig().safety;
  safety.T_flange_camera = params.calibration.tof.T_flange_sensor;
  const CalibrationRoute route = routeCalibration(plan, safety, devices::MelfaSimOptions{}.start_joints);
  EXPECT_EQ(route.moves.order.size(), 12u);
  EXPECT_TRUE(route.moves.skipped.empty());
  EXPECT_TRUE(route.pose_check);
}

TEST(CalibrationSession, TwoViewsAreADegenerateSet) {
  CalibrationSessionParams params;
  params.views = 2;  // one relative motion: one rotation axis cannot determine AX = XB
  const CalibrationPlan plan = planCalibration(params);
  ASSERT_FALSE(plan.pose_check);
  EXPECT_NE(plan.pose_check.error().message.find("pose"), std::string::npos);
}

TEST(CalibrationSession, TheTrueMountingIsTheDrawingMovedByTheOffset) {
  CalibrationSessionParams params;
  params.sensor = CalibrationSensor::Tof;
  params.true_offset_m = Eigen::Vector3d(0.003, -0.004, 0.002);
  const CalibrationPlan plan = planCalibration(params);
  // A pure translation: 5.385 mm = |(3, -4, 2)| mm, no rotation.
  EXPECT_NEAR(mountingDistanceMm(plan.truth, plan.drawing), std::sqrt(29.0), 1e-9);
  EXPECT_NEAR(mountingAngleDeg(plan.truth, plan.drawing), 0.0, 1e-9);
}

TEST(CalibrationSession, NoBoardInAnyViewSaysWhereToLook) {
  CalibrationSessionParams params;
  const CalibrationPlan plan = planCalibration(params);
  CalibrationCaptures captures;
  for (std::size_t i = 0; i < 4; ++i)  // uniform grey: no board to find
    captures.images.push_back({"view_" + std::to_string(i), cv::Mat(400, 600, CV_8UC1, cv::Scalar(128)),
                               plan.T_base_flange[i]});
  auto outcome = solveCalibration(plan, captures, "2026-12-18");
  ASSERT_FALSE(outcome);
  EXPECT_NE(outcome.error().message.find("not found in any view"), std::string::npos)
      << outcome.error().message;
}

}  // namespace
}  // namespace phenoarm::calib
