// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/cloud_selection.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace phenoarm::core {
namespace {

// Five points whose every per-point field encodes its index, so a selection can be checked
// field by field.
MergedCloud fivePoints() {
  MergedCloud c;
  for (int i = 0; i < 5; ++i) {
    c.points_base.emplace_back(static_cast<float>(i), 0.0f, 0.0f);
    c.view_index.push_back(static_cast<std::uint8_t>(i % 3));
    c.pixel_index.push_back(static_cast<std::uint32_t>(100 + i));
    c.confidence.push_back(0.1f * static_cast<float>(i));
    c.amplitude.push_back(10.0f * static_cast<float>(i));
  }
  c.raw_samples = 50;
  c.invalid_samples = 7;
  c.rejected_samples = 3;
  return c;
}

void expectIsPoint(const MergedCloud& c, std::size_t k, int i) {
  EXPECT_EQ(c.points_base[k].x(), static_cast<float>(i));
  EXPECT_EQ(c.view_index[k], i % 3);
  EXPECT_EQ(c.pixel_index[k], static_cast<std::uint32_t>(100 + i));
  EXPECT_FLOAT_EQ(c.confidence[k], 0.1f * static_cast<float>(i));
  EXPECT_FLOAT_EQ(c.amplitude[k], 10.0f * static_cast<float>(i));
}

TEST(SelectPoints, IndicesKeepEveryArrayParallelAndInOrder) {
  const MergedCloud out = selectPoints(fivePoints(), std::vector<std::size_t>{4, 1, 1});
  ASSERT_EQ(out.points_base.size(), 3u);
  ASSERT_EQ(out.view_index.size(), 3u);
  ASSERT_EQ(out.pixel_index.size(), 3u);
  ASSERT_EQ(out.confidence.size(), 3u);
  ASSERT_EQ(out.amplitude.size(), 3u);
  expectIsPoint(out, 0, 4);
  expectIsPoint(out, 1, 1);
  expectIsPoint(out, 2, 1);
  // The counters describe the views the cloud came from, not the selection.
  EXPECT_EQ(out.raw_samples, 50u);
  EXPECT_EQ(out.invalid_samples, 7u);
  EXPECT_EQ(out.rejected_samples, 3u);
}

TEST(SelectPoints, MaskKeepsTheMarkedPointsInOriginalOrder) {
  const MergedCloud out = selectPoints(fivePoints(), std::vector<std::uint8_t>{0, 1, 0, 1, 1});
  ASSERT_EQ(out.points_base.size(), 3u);
  expectIsPoint(out, 0, 1);
  expectIsPoint(out, 1, 3);
  expectIsPoint(out, 2, 4);
}

TEST(SelectPoints, EmptyArraysOfAHandBuiltCloudStayEmpty) {
  MergedCloud c;
  c.points_base = {{0, 0, 0}, {1, 1, 1}};
  const MergedCloud out = selectPoints(c, std::vector<std::size_t>{1});
  ASSERT_EQ(out.points_base.size(), 1u);
  EXPECT_EQ(out.points_base[0].x(), 1.0f);
  EXPECT_TRUE(out.view_index.empty());
  EXPECT_TRUE(out.pixel_index.empty());
  EXPECT_TRUE(out.confidence.empty());
  EXPECT_TRUE(out.amplitude.empty());
}

TEST(SelectPoints, BadArgumentsAreBugsAndThrow) {
  MergedCloud c = fivePoints();
  EXPECT_THROW(selectPoints(c, std::vector<std::size_t>{5}), std::out_of_range);
  EXPECT_THROW(selectPoints(c, std::vector<std::uint8_t>{1, 1}), std::invalid_argument);
  c.pixel_index.pop_back();
  EXPECT_THROW(selectPoints(c, std::vector<std::size_t>{0}), std::invalid_argument);
}

TEST(MaskToIndices, ListsTheNonZeroEntries) {
  EXPECT_EQ(maskToIndices({0, 2, 0, 1}), (std::vector<std::size_t>{1, 3}));
  EXPECT_TRUE(maskToIndices({}).empty());
}

}  // namespace
}  // namespace phenoarm::core
