// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/pose_set_check.h"

#include <gtest/gtest.h>

namespace phenoarm::calib {
namespace {

constexpr double kDeg = M_PI / 180.0;

core::Pose pose(double x, double y, double z, const Eigen::Matrix3d& r) {
  core::Pose T = core::Pose::Identity();
  T.linear() = r;
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Flange pointing down, as when the camera looks at the table.
const Eigen::Matrix3d kDown = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();

Eigen::Matrix3d tilt(double deg, const Eigen::Vector3d& axis) {
  return kDown * Eigen::AngleAxisd(deg * kDeg, axis.normalized()).toRotationMatrix();
}

TEST(PoseSetCheck, FewerThanThreePosesRefused) {
  const auto s = checkPoseSet(
      {pose(0.5, 0, 0.4, kDown), pose(0.5, 0.1, 0.4, tilt(20, Eigen::Vector3d::UnitX()))});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("at least 3"), std::string::npos) << s.error().message;
}

TEST(PoseSetCheck, PureTranslationsRefused) {
  const auto s = checkPoseSet({pose(0.5, 0, 0.4, kDown), pose(0.6, 0, 0.4, kDown),
                               pose(0.5, 0.1, 0.5, kDown), pose(0.4, -0.1, 0.45, kDown)});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("only by translation"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("tilt"), std::string::npos);
}

TEST(PoseSetCheck, RotationsAboutOneAxisRefused) {
  // Turning about the flange z axis only (as a wrist roll) at several positions.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const auto s =
      checkPoseSet({pose(0.5, 0, 0.4, tilt(0, z)), pose(0.55, 0, 0.4, tilt(30, z)),
                    pose(0.5, 0.05, 0.4, tilt(-45, z)), pose(0.5, 0, 0.45, tilt(90, z))});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("one axis"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("perpendicular"), std::string::npos);
}

TEST(PoseSetCheck, SmallWobbleBelowThresholdCountsAsTranslation) {
  // 1 degree tilts are below the 5 degree default: they cannot fix the rotation.
  const auto s =
      checkPoseSet({pose(0.5, 0, 0.4, kDown), pose(0.6, 0, 0.4, tilt(1, Eigen::Vector3d::UnitX())),
                    pose(0.5, 0.1, 0.4, tilt(1, Eigen::Vector3d::UnitY()))});
  EXPECT_FALSE(s.ok());
}

TEST(PoseSetCheck, TiltsAboutTwoAxesAccepted) {
  const auto s =
      checkPoseSet({pose(0.5, 0, 0.4, kDown), pose(0.6, 0, 0.4, tilt(20, Eigen::Vector3d::UnitX())),
                    pose(0.5, 0.1, 0.4, tilt(20, Eigen::Vector3d::UnitY()))});
  EXPECT_TRUE(s.ok()) << s.error().message;
}

}  // namespace
}  // namespace phenoarm::calib
