// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/scene_cloud.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/pcd_io.h"
#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A session of one 2 x 1 view: pixel 0 at tof (1, 0, 0), pixel 1 invalid (NaN).
core::LoadedSession twoPixelSession(const std::filesystem::path& dir) {
  core::LoadedSession session;
  session.dir = dir;
  session.manifest.calibration.T_flange_tof =
      core::Pose(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  core::ViewRecord view;
  view.file = "views/view_00.pcd";
  view.T_base_flange = core::Pose(Eigen::Translation3d(1.0, 2.0, 3.0));
  session.manifest.views.push_back(view);
  core::Cloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.points.resize(2);
  cloud.points[0].x = 1.0f;
  cloud.points[0].y = 0.0f;
  cloud.points[0].z = 0.0f;
  session.views.push_back(cloud);
  return session;
}

core::LabelImage labels(std::vector<std::uint32_t> values) {
  core::LabelImage image;
  image.width = static_cast<std::uint32_t>(values.size());
  image.labels = std::move(values);
  return image;
}

TEST(BuildSceneCloud, MovesPointsIntoBaseFrameAndDropsInvalid) {
  test::TempDir dir;
  const SceneCloud cloud = buildSceneCloud(twoPixelSession(dir.path()));
  // Only pixel 0 is valid. T_flange_tof turns tof +x into flange +y: (0, 1, 0); the flange
  // sits at (1, 2, 3) in base, so p_base = (1, 3, 3).
  ASSERT_EQ(cloud.points_base.size(), 1u);
  EXPECT_NEAR(cloud.points_base[0].x(), 1.0f, 1e-6f);
  EXPECT_NEAR(cloud.points_base[0].y(), 3.0f, 1e-6f);
  EXPECT_NEAR(cloud.points_base[0].z(), 3.0f, 1e-6f);
  ASSERT_EQ(cloud.view_index.size(), 1u);
  EXPECT_EQ(cloud.view_index[0], 0u);
  ASSERT_EQ(cloud.T_base_tof.size(), 1u);
  EXPECT_TRUE(cloud.T_base_tof[0].translation().isApprox(Eigen::Vector3d(1.0, 2.0, 3.0)));
}

TEST(BuildSceneCloud, WithoutTruthFolderHasNoLabelsAndSaysWhy) {
  test::TempDir dir;
  const SceneCloud cloud = buildSceneCloud(twoPixelSession(dir.path()));
  EXPECT_FALSE(cloud.hasTruthLabels());
  EXPECT_NE(cloud.note.find("view_00_labels.pcd"), std::string::npos) << cloud.note;
}

TEST(BuildSceneCloud, ReadsTruthLabelsOfValidPixels) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "truth");
  ASSERT_TRUE(core::writeLabelPcd(dir.path() / "truth" / "view_00_labels.pcd",
                                  labels({core::kLabelStem, 7})));
  const SceneCloud cloud = buildSceneCloud(twoPixelSession(dir.path()));
  // Pixel 1 is invalid, so only pixel 0's label (stem) remains.
  ASSERT_TRUE(cloud.hasTruthLabels()) << cloud.note;
  ASSERT_EQ(cloud.labels.size(), 1u);
  EXPECT_EQ(cloud.labels[0], core::kLabelStem);
  EXPECT_TRUE(cloud.note.empty());
}

TEST(BuildSceneCloud, IgnoresTruthLabelsOfWrongSize) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "truth");
  ASSERT_TRUE(core::writeLabelPcd(dir.path() / "truth" / "view_00_labels.pcd", labels({1, 1, 1})));
  const SceneCloud cloud = buildSceneCloud(twoPixelSession(dir.path()));
  EXPECT_FALSE(cloud.hasTruthLabels());
  // 3 labels for a 2-pixel view: the note names both numbers.
  EXPECT_NE(cloud.note.find("3 labels"), std::string::npos) << cloud.note;
  EXPECT_NE(cloud.note.find("2 pixels"), std::string::npos) << cloud.note;
}

}  // namespace
}  // namespace phenoarm::ui
