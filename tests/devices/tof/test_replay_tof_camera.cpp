// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/tof/replay_tof_camera.h"

#include <gtest/gtest.h>

#include "devices/sim/session_simulator.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::devices {
namespace {

using phenoarm::testing::TempDir;

TEST(ReplayTofCamera, PlaysTheViewsInOrderThenSaysItIsDone) {
  TempDir tmp("replay_tof");
  core::NullProgress progress;
  auto dir = sim::simulateSession(sim::SimulatedSessionParams{}, 8, tmp.path(),
                                  "2026-12-14T10:03:22Z", progress);
  ASSERT_TRUE(dir.ok()) << dir.error().message;
  auto recorded = core::loadSession(*dir);
  ASSERT_TRUE(recorded.ok());

  ReplayTofCamera camera(*dir);
  EXPECT_FALSE(camera.capture().ok());  // not open yet
  ASSERT_TRUE(camera.open().ok());
  const std::size_t views = recorded->views.size();
  ASSERT_GE(views, 2u);
  EXPECT_EQ(camera.remaining(), views);
  for (std::size_t i = 0; i < views; ++i) {
    auto frame = camera.capture();
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    ASSERT_EQ(frame->cloud.size(), recorded->views[i].size());
    // Same frame, point for point (NaN pixels compare unequal, so compare their validity).
    for (std::size_t k = 0; k < frame->cloud.size(); k += 97) {
      EXPECT_EQ(frame->cloud.points[k].valid(), recorded->views[i].points[k].valid());
      if (frame->cloud.points[k].valid()) {
        EXPECT_EQ(frame->cloud.points[k].z, recorded->views[i].points[k].z);
      }
    }
    EXPECT_TRUE(frame->labels.has_value());  // the simulated session has truth labels
  }
  auto done = camera.capture();
  ASSERT_FALSE(done.ok());
  EXPECT_EQ(done.error().code, core::ErrorCode::NotFound);
  EXPECT_NE(done.error().message.find("all " + std::to_string(views) + " views"),
            std::string::npos);
  EXPECT_EQ(camera.deviceInfo().at("backend"), "replay");
}

TEST(ReplayTofCamera, MissingSessionFailsToOpenNamingTheFolder) {
  TempDir tmp("replay_tof");
  ReplayTofCamera camera(tmp.path() / "nothing");
  auto s = camera.open();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("nothing"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::devices
