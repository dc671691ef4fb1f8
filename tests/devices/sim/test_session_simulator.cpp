// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/session_simulator.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "core/pcd_io.h"
#include "core/pose.h"
#include "core/session.h"
#include "core/truth.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::devices::sim {
namespace {

namespace fs = std::filesystem;
using phenoarm::testing::TempDir;

constexpr const char* kCreated = "2026-12-14T10:03:22Z";

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

core::Result<fs::path> simulate(const fs::path& out, std::uint64_t seed, GrowthStage stage = GrowthStage::V3) {
  SimulatedSessionParams params;
  params.plant.stage = stage;
  core::NullProgress progress;
  return simulateSession(params, seed, out, kCreated, progress);
}

/// Cancels as soon as the first view is about to render.
class CancelAtFirstView final : public core::Progress {
 public:
  void report(double, std::string_view stage) override { rendering_ = stage.rfind("rendering", 0) == 0; }
  bool cancelled() const override { return rendering_; }

 private:
  bool rendering_ = false;
};

TEST(SessionSimulator, WritesACompleteLoadableSession) {
  TempDir tmp("sim");
  auto dir = simulate(tmp.path(), 11);
  ASSERT_TRUE(dir.ok()) << dir.error().message;
  EXPECT_EQ(dir->filename(), "2026-12-14T10-03-22Z_SIM-11");  // id from the creation time and plant
  auto session = core::loadSession(*dir);
  ASSERT_TRUE(session.ok()) << session.error().message;
  ASSERT_EQ(session->views.size(), 5u);  // right to left
  EXPECT_EQ(session->manifest.plant.id, "SIM-11");
  for (const core::Cloud& view : session->views) {
    EXPECT_EQ(view.width, 176u);
    EXPECT_EQ(view.height, 144u);
  }
  auto truth = core::readTruth(*dir);
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  EXPECT_EQ(truth->leaf_count, 4);  // V3: three collared leaves and the whorl leaf
  EXPECT_FALSE(fs::exists(tmp.path() / "2026-12-14T10-03-22Z_SIM-11.partial"));
}

TEST(SessionSimulator, SameSeedSameBytes) {
  TempDir a("sim_a"), b("sim_b");
  auto da = simulate(a.path(), 3);
  auto db = simulate(b.path(), 3);
  ASSERT_TRUE(da.ok() && db.ok());
  for (const char* file : {"session.json", "views/view_00.pcd", "views/view_02.pcd", "truth/truth.json",
                           "truth/view_01_labels.pcd"}) {
    EXPECT_EQ(readBytes(*da / file), readBytes(*db / file)) << file;
  }
  TempDir c("sim_c");
  auto dc = simulate(c.path(), 4);
  ASSERT_TRUE(dc.ok());
  EXPECT_NE(readBytes(*da / "views/view_01.pcd"), readBytes(*dc / "views/view_01.pcd"));
}

TEST(SessionSimulator, RecordedPoseIsTheControllerPose) {
  TempDir tmp("sim");
  auto dir = simulate(tmp.path(), 5);
  ASSERT_TRUE(dir.ok());
  auto manifest = core::readSessionManifest(*dir);
  ASSERT_TRUE(manifest.ok());
  for (const core::ViewRecord& view : manifest->views) {
    auto reported = core::parseControllerPoseString(view.controller_pose);
    ASSERT_TRUE(reported.ok()) << view.controller_pose;
    // The manifest pose is the controller string converted, so the two agree to rounding.
    EXPECT_TRUE(core::poseFromController(*reported).isApprox(view.T_base_flange, 1e-9));
  }
}

TEST(SessionSimulator, EveryViewSeesThePlantAndTheLabelsMatchTheViews) {
  TempDir tmp("sim");
  auto dir = simulate(tmp.path(), 8, GrowthStage::V5);
  ASSERT_TRUE(dir.ok());
  auto session = core::loadSession(*dir);
  ASSERT_TRUE(session.ok());
  for (std::size_t v = 0; v < session->views.size(); ++v) {
    char name[64];
    std::snprintf(name, sizeof name, "truth/view_%02zu_labels.pcd", v);
    auto labels = core::readLabelPcd(*dir / name);
    ASSERT_TRUE(labels.ok()) << labels.error().message;
    ASSERT_EQ(labels->labels.size(), session->views[v].size());
    std::size_t stem = 0, leaf = 0, valid_plant = 0;
    for (std::size_t i = 0; i < labels->labels.size(); ++i) {
      const std::uint32_t label = labels->labels[i];
      stem += label == core::kLabelStem;
      leaf += core::isLeafLabel(label);
      valid_plant += label != core::kLabelBackground && session->views[v].points[i].valid();
    }
    // A V5 plant at 0.8 m covers hundreds of the 25,344 pixels; the stem at least a few.
    EXPECT_GT(stem, 10u) << "view " << v;
    EXPECT_GT(leaf, 300u) << "view " << v;
    EXPECT_GT(valid_plant, 300u) << "view " << v;
  }
}

TEST(SessionSimulator, MergedViewsAgreeInTheBaseFrame) {
  TempDir tmp("sim");
  auto dir = simulate(tmp.path(), 9);
  ASSERT_TRUE(dir.ok());
  auto session = core::loadSession(*dir);
  ASSERT_TRUE(session.ok());
  // The pot rim is seen by every view; its highest points in the base frame must be at the
  // same height in each view, which fails if any pose in the chain is wrong.
  const double soil = soilSurfaceHeight(SceneParams{});
  for (std::size_t v = 0; v < session->views.size(); ++v) {
    const core::Pose T_base_tof = session->manifest.views[v].T_base_flange * session->manifest.calibration.T_flange_tof;
    std::size_t near_soil = 0;
    for (const core::TofPoint& p : session->views[v].points) {
      if (!p.valid()) continue;
      const Eigen::Vector3d q = T_base_tof * Eigen::Vector3d(p.x, p.y, p.z);
      const double r = (q.head<2>() - SceneParams{}.pot_center_xy).norm();
      if (r < 0.03 && std::abs(q.z() - soil) < 0.01) ++near_soil;  // soil around the stem base
    }
    EXPECT_GT(near_soil, 5u) << "view " << v << " does not see the soil where it should be";
  }
}

TEST(SessionSimulator, CancelledSimulationLeavesNothing) {
  TempDir tmp("sim");
  SimulatedSessionParams params;
  CancelAtFirstView progress;
  auto dir = simulateSession(params, 1, tmp.path(), kCreated, progress);
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.error().code, core::ErrorCode::Cancelled);
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(SessionSimulator, RefusesToOverwriteASession) {
  TempDir tmp("sim");
  ASSERT_TRUE(simulate(tmp.path(), 2).ok());
  const std::string before = readBytes(tmp.path() / "2026-12-14T10-03-22Z_SIM-2" / "session.json");
  auto again = simulate(tmp.path(), 2);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("already exists"), std::string::npos);
  EXPECT_EQ(readBytes(tmp.path() / "2026-12-14T10-03-22Z_SIM-2" / "session.json"), before);
}

TEST(SessionSimulator, BadCreationTimeIsAnError) {
  TempDir tmp("sim");
  SimulatedSessionParams params;
  core::NullProgress progress;
  auto dir = simulateSession(params, 1, tmp.path(), "yesterday", progress);
  ASSERT_FALSE(dir.ok());
  EXPECT_NE(dir.error().message.find("yesterday"), std::string::npos);
}

TEST(ViewArc, CamerasLookAtTheTargetFromTheGivenDistance) {
  const Eigen::Vector3d target(0.8, 0.0, 0.4);
  ViewArc arc;
  const auto poses = planViewArc(target, arc);
  ASSERT_EQ(poses.size(), arc.azimuths_deg.size());
  for (const core::Pose& T_base_tof : poses) {
    EXPECT_NEAR((T_base_tof.translation() - target).norm(), arc.distance_m, 1e-12);
    // The target lies on the optical axis: at (0, 0, distance) in the camera frame.
    EXPECT_TRUE((T_base_tof.inverse() * target).isApprox(Eigen::Vector3d(0, 0, arc.distance_m), 1e-9));
    // Image x is horizontal, so the image is upright.
    EXPECT_NEAR(T_base_tof.linear().col(0).z(), 0.0, 1e-12);
    EXPECT_GT(T_base_tof.linear().col(1).z(), -1.0);
    EXPECT_LT(T_base_tof.linear().col(1).z(), 0.0);  // image down points down in the world
  }
}

}  // namespace
}  // namespace phenoarm::devices::sim
