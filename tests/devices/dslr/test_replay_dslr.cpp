// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/replay_dslr.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/image_io.h"
#include "tests/support/temp_dir.h"

using phenoarm::devices::ReplayDslr;

TEST(ReplayDslr, ReplaysInNameOrderThenStops) {
  phenoarm::testing::TempDir dir("replay_dslr");
  for (int k : {2, 0, 1}) {
    auto img = phenoarm::core::Image8::zeros(8, 6, 3);
    img.at(0, 0, 0) = static_cast<std::uint8_t>(10 * k);
    ASSERT_TRUE(
        phenoarm::core::writeImage(dir.path() / ("img" + std::to_string(k) + ".png"), img).ok());
  }
  std::ofstream(dir.path() / "notes.txt") << "not an image\n";  // ignored: not an image extension
  auto dslr = ReplayDslr::open(dir.path());
  ASSERT_TRUE(dslr.ok()) << dslr.error().message;
  EXPECT_EQ(dslr->imageCount(), 3u);
  for (int k = 0; k < 3; ++k) {
    auto shot = dslr->capture();
    ASSERT_TRUE(shot.ok()) << shot.error().message;
    EXPECT_EQ(shot->rgb.at(0, 0, 0), 10 * k);  // PNG is lossless
    EXPECT_EQ(shot->metadata.sequence, static_cast<std::uint64_t>(k));
    EXPECT_NE(shot->metadata.source.find("img" + std::to_string(k)), std::string::npos);
  }
  auto end = dslr->capture();
  ASSERT_FALSE(end.ok());
  EXPECT_EQ(end.error().code, phenoarm::core::ErrorCode::NotFound);
}

TEST(ReplayDslr, LoopsWhenAsked) {
  phenoarm::testing::TempDir dir("replay_loop");
  ASSERT_TRUE(
      phenoarm::core::writeImage(dir.path() / "a.png", phenoarm::core::Image8::zeros(4, 4, 3))
          .ok());
  auto dslr = ReplayDslr::open(dir.path(), true);
  ASSERT_TRUE(dslr.ok());
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(dslr->capture().ok());
}

TEST(ReplayDslr, MissingOrEmptyFolderIsNotFound) {
  EXPECT_EQ(ReplayDslr::open("/nonexistent/phenoarm").error().code,
            phenoarm::core::ErrorCode::NotFound);
  phenoarm::testing::TempDir dir("replay_empty");
  EXPECT_EQ(ReplayDslr::open(dir.path()).error().code, phenoarm::core::ErrorCode::NotFound);
}
