// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/view_plan.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "calibration/pose_set_check.h"

namespace phenoarm::calib {
namespace {

TEST(ViewPlan, EveryViewLooksAtTheTargetFromTheGivenDistance) {
  const Eigen::Vector3d target(0.55, -0.1, 0.02), up = Eigen::Vector3d::UnitZ();
  ViewPlanParams p;
  const std::vector<core::Pose> views = planBoardViews(target, up, p);
  ASSERT_EQ(views.size(), 12u);
  for (const core::Pose& T : views) {
    // The target lies on the optical axis (+z of the camera) at distance_m.
    const Eigen::Vector3d in_camera = T.inverse() * target;
    EXPECT_NEAR(in_camera.x(), 0.0, 1e-9);
    EXPECT_NEAR(in_camera.y(), 0.0, 1e-9);
    EXPECT_NEAR(in_camera.z(), p.distance_m, 1e-9);
    EXPECT_TRUE(T.linear().isUnitary(1e-9));
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-9);
    // Never more than max_tilt_deg off the normal.
    const double tilt = std::acos(std::clamp(-T.linear().col(2).dot(up), -1.0, 1.0)) * 180.0 / M_PI;
    EXPECT_LE(tilt, p.max_tilt_deg + 1e-9);
  }
  // The first view is straight above.
  EXPECT_NEAR(views[0].translation().z(), target.z() + p.distance_m, 1e-9);
}

TEST(ViewPlan, PlannedViewsPassThePoseSetCheck) {
  const auto views = planBoardViews(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(checkPoseSet(views).ok());
}

}  // namespace
}  // namespace phenoarm::calib
