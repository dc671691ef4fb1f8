// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/safety_volume.h"

#include <gtest/gtest.h>

#include <limits>

namespace phenoarm::devices {
namespace {

// A small config whose numbers make each expected outcome easy to see.
SafetyConfig testConfig() {
  SafetyConfig c;
  c.flange_box.min_m = Eigen::Vector3d(-0.5, -0.5, 0.0);
  c.flange_box.max_m = Eigen::Vector3d(0.5, 0.5, 0.8);
  c.camera_box = c.flange_box;
  c.T_flange_camera = core::Pose::Identity();
  c.T_flange_camera.translation() = Eigen::Vector3d(0, 0, 0.1);  // camera 100 mm along flange z
  c.flange_clearance_m = 0.05;
  c.camera_clearance_m = 0.05;
  c.plant.centre_xy_m = Eigen::Vector2d(0.3, 0.0);
  c.plant.radius_m = 0.1;
  c.plant.z_min_m = 0.0;
  c.plant.z_max_m = 0.5;
  c.max_override_percent = 30;
  return c;
}

core::Pose at(double x, double y, double z) {
  core::Pose T = core::Pose::Identity();  // flange z = base z: the camera sits 100 mm above
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(SafetyVolume, InsideAndClearIsAccepted) {
  // Flange (-0.2, 0, 0.3): 50 mm clearance fits; camera at z 0.4 also; plant 0.5 m away.
  EXPECT_TRUE(checkSafeTarget(testConfig(), at(-0.2, 0, 0.3)).ok());
}

TEST(SafetyVolume, FlangeOutsideTheBoxIsRefusedNotClamped) {
  // |x| = 0.47 + 0.05 clearance = 0.52 > 0.5; 0.44 + 0.05 = 0.49 fits.
  auto s = checkSafeTarget(testConfig(), at(-0.47, 0, 0.3));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("on x"), std::string::npos) << s.error().message;
  EXPECT_TRUE(checkSafeTarget(testConfig(), at(-0.44, 0, 0.3)).ok());
  s = checkSafeTarget(testConfig(), at(0.0, 0.47, 0.3));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("flange"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("on y"), std::string::npos) << s.error().message;
}

TEST(SafetyVolume, CameraOutsideItsBoxIsRefused) {
  // Flange z = 0.68 is fine for the flange (0.73 < 0.8) but the camera at 0.78 + 0.05 is not.
  auto s = checkSafeTarget(testConfig(), at(-0.2, 0, 0.68));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("camera"), std::string::npos) << s.error().message;
}

TEST(SafetyVolume, KeepOutCylinderAroundThePlant) {
  // 0.14 m from the plant axis < 0.1 radius + 0.05 clearance: refused.
  auto s = checkSafeTarget(testConfig(), at(0.3, 0.14, 0.2));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("keep-out"), std::string::npos) << s.error().message;
  // 0.16 m from the axis clears it.
  EXPECT_TRUE(checkSafeTarget(testConfig(), at(0.3, 0.16, 0.2)).ok());
  // Above the cylinder top (0.5) with clearance: flange at 0.56, camera at 0.66: allowed.
  EXPECT_TRUE(checkSafeTarget(testConfig(), at(0.3, 0.0, 0.56)).ok());
}

TEST(SafetyVolume, OverrideLimit) {
  const SafetyConfig c = testConfig();
  EXPECT_TRUE(checkSafeOverride(c, 30).ok());
  EXPECT_TRUE(checkSafeOverride(c, 1).ok());
  EXPECT_FALSE(checkSafeOverride(c, 31).ok());
  EXPECT_FALSE(checkSafeOverride(c, 0).ok());
}

TEST(SafetyVolume, BadConfigOrNonFiniteTargetIsAnError) {
  SafetyConfig c = testConfig();
  c.flange_box.max_m.x() = -1;  // max below min
  EXPECT_FALSE(validateSafetyConfig(c).ok());
  EXPECT_FALSE(checkSafeTarget(c, at(0, 0, 0.3)).ok());
  c = testConfig();
  c.max_override_percent = 0;
  EXPECT_FALSE(validateSafetyConfig(c).ok());
  EXPECT_FALSE(
      checkSafeTarget(testConfig(), at(std::numeric_limits<double>::quiet_NaN(), 0, 0.3)).ok());
  EXPECT_TRUE(validateSafetyConfig(defaultSafetyConfig()).ok());
}

}  // namespace
}  // namespace phenoarm::devices
