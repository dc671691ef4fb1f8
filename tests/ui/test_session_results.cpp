// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_results.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/pcd_io.h"
#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

// A results/ folder with a one-leaf traits.json and, when `with_cloud`, a 3-point cloud.
void writeResults(const fs::path& session, bool with_cloud) {
  fs::create_directories(session / "results");
  core::TraitsDocument doc;
  doc.session_id = "S";
  doc.traits.leaf_count = 1;
  core::LeafTraits leaf;
  leaf.index = 1;
  leaf.length_m = 0.2;
  doc.traits.leaves.push_back(leaf);
  ASSERT_TRUE(core::writeTraits(session, doc));
  if (with_cloud) {
    const core::LabelledCloud cloud{{0, 0, 0, core::kLabelStem}, {0, 0, 0.1f, core::leafLabel(1)}, {1, 1, 1, 0}};
    ASSERT_TRUE(core::writeLabelledCloudPcd(session / "results" / "segmented.pcd", cloud));
  }
}

TEST(LoadSessionResults, UnprocessedSessionHasNone) {
  test::TempDir dir;
  const auto results = loadSessionResults(dir.path());
  ASSERT_TRUE(results) << results.error().message;
  EXPECT_FALSE(results->has_value());
}

TEST(LoadSessionResults, ReadsTraitsAndSegmentedCloud) {
  test::TempDir dir;
  writeResults(dir.path(), true);
  const auto results = loadSessionResults(dir.path());
  ASSERT_TRUE(results) << results.error().message;
  ASSERT_TRUE(results->has_value());
  const SessionResults& r = **results;
  EXPECT_EQ(r.traits.traits.leaf_count, 1);
  ASSERT_EQ(r.traits.traits.leaves.size(), 1u);
  EXPECT_NEAR(*r.traits.traits.leaves[0].length_m, 0.2, 1e-12);
  ASSERT_EQ(r.segmented.size(), 3u);  // the three points written
  EXPECT_EQ(r.segmented[1].label, core::leafLabel(1));
  EXPECT_TRUE(r.hasSegmented());
  EXPECT_TRUE(r.segmented_note.empty());
}

TEST(LoadSessionResults, MissingCloudKeepsTraitsAndSaysWhy) {
  test::TempDir dir;
  writeResults(dir.path(), false);
  const auto results = loadSessionResults(dir.path());
  ASSERT_TRUE(results) << results.error().message;
  ASSERT_TRUE(results->has_value());
  EXPECT_EQ((*results)->traits.traits.leaf_count, 1);
  EXPECT_FALSE((*results)->hasSegmented());
  EXPECT_NE((*results)->segmented_note.find("segmented.pcd"), std::string::npos) << (*results)->segmented_note;
}

TEST(LoadSessionResults, CorruptTraitsIsAnErrorNamingTheFile) {
  test::TempDir dir;
  writeResults(dir.path(), true);
  std::ofstream(dir.path() / "results" / "traits.json") << "{\"schema\": \"phenoarm.traits/1\", \"leaves\": [";
  const auto results = loadSessionResults(dir.path());
  ASSERT_FALSE(results);
  EXPECT_NE(results.error().message.find("traits.json"), std::string::npos) << results.error().message;
  EXPECT_NE(results.error().message.find("Process the session again"), std::string::npos) << results.error().message;
}

}  // namespace
}  // namespace phenoarm::ui
