// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/tof/sim_tof_camera.h"

#include <gtest/gtest.h>

#include "devices/acquisition/station_config.h"
#include "devices/acquisition/view_planner.h"
#include "devices/sim/scene.h"

namespace phenoarm::devices {
namespace {

/// The station without a plant, and the default plan's flange targets to look from.
struct Fixture {
  sim::Mesh world = sim::buildStationScene(acquisitionSceneParams());
  StationConfig station = simulatedStationConfig();
  ViewPlan plan =
      planViews(station, sim::ViewArc{}, {0, 0, 1.5707963267948966, 0, 1.5707963267948966, 0});
  SimTofOptions options() const {
    SimTofOptions o;
    o.T_flange_tof = station.calibration.T_flange_tof;
    return o;
  }
};

std::size_t validPoints(const core::Cloud& c) {
  std::size_t n = 0;
  for (const core::TofPoint& p : c.points) n += p.valid();
  return n;
}

TEST(SimTofCamera, RendersFromThePoseTheSourceGivesAtCaptureTime) {
  Fixture f;
  core::Pose where = f.plan.views[0].T_base_flange;
  SimTofCamera camera(
      f.world, [&] { return core::Result<core::Pose>(where); }, f.options());
  ASSERT_TRUE(camera.open().ok());
  auto a = camera.capture();
  where = f.plan.views[2].T_base_flange;  // the arm moved: the next frame follows it
  auto b = camera.capture();
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->cloud.width, 176u);
  EXPECT_EQ(a->cloud.height, 144u);
  ASSERT_TRUE(a->labels.has_value());
  // Both see the station (the table and the wall fill the background of every default view).
  EXPECT_GT(validPoints(a->cloud), a->cloud.size() / 2);
  // Mirror-image views of a mirror-symmetric station: the centre pixel measures about the
  // same range, but the frames are not the same frame.
  const core::TofPoint& ca = a->cloud.at(88, 72);
  const core::TofPoint& cb = b->cloud.at(88, 72);
  ASSERT_TRUE(ca.valid() && cb.valid());
  EXPECT_NEAR(ca.z, cb.z, 0.03);
  EXPECT_NE(a->cloud.at(10, 72).z, b->cloud.at(10, 72).z);
  EXPECT_EQ(camera.captures(), 2);
  EXPECT_EQ(camera.deviceInfo().at("backend"), "sim");
}

TEST(SimTofCamera, PoseSourceFailureIsADeviceErrorCarryingItsMessage) {
  Fixture f;
  SimTofCamera camera(
      f.world,
      [] {
        return core::Result<core::Pose>(core::makeError(core::ErrorCode::Io, "arm link down"));
      },
      f.options());
  auto r = camera.capture();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Device);
  EXPECT_NE(r.error().message.find("arm link down"), std::string::npos);
}

TEST(SimTofCamera, InjectedFaultFailsThatCaptureOnly) {
  Fixture f;
  SimTofOptions o = f.options();
  o.fail_at_capture = 2;
  SimTofCamera camera(
      f.world, [&] { return core::Result<core::Pose>(f.plan.views[1].T_base_flange); }, o);
  EXPECT_TRUE(camera.capture().ok());
  auto second = camera.capture();
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, core::ErrorCode::Device);
  EXPECT_TRUE(camera.capture().ok());
}

}  // namespace
}  // namespace phenoarm::devices
