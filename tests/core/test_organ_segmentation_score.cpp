// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/organ_segmentation_score.h"

#include <gtest/gtest.h>

#include "core/types.h"

namespace phenoarm::core {
namespace {

constexpr std::uint32_t S = kLabelStem, B = kLabelBackground;
constexpr std::uint32_t L1 = leafLabel(1), L2 = leafLabel(2), L3 = leafLabel(3);

TEST(OrganSegmentationScore, PerfectUpToLeafNumbering) {
  const std::vector<std::uint32_t> truth = {S, S, L1, L1, L2, L2, L2};
  const std::vector<std::uint32_t> pred = {S, S, L2, L2, L1, L1, L1};
  const auto s = scoreOrganSegmentation(truth, pred);
  EXPECT_EQ(s.points, 7u);
  EXPECT_TRUE(s.leaf_count_exact);
  EXPECT_DOUBLE_EQ(s.stem_leaf_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.organ_accuracy, 1.0);
  EXPECT_EQ(s.leaves_recovered, 2);
  EXPECT_DOUBLE_EQ(s.stem_recall, 1.0);
  EXPECT_DOUBLE_EQ(s.stem_precision, 1.0);
}

TEST(OrganSegmentationScore, MergedLeavesCostTheSmallerOne) {
  // Truth leaves of 2 and 3 points predicted as one leaf: the match keeps the 3-point leaf,
  // so 2 stem + 3 = 5 of 7 points are in the right organ; every class is still right.
  const std::vector<std::uint32_t> truth = {S, S, L1, L1, L2, L2, L2};
  const std::vector<std::uint32_t> pred = {S, S, L3, L3, L3, L3, L3};
  const auto s = scoreOrganSegmentation(truth, pred);
  EXPECT_FALSE(s.leaf_count_exact);
  EXPECT_EQ(s.truth_leaves, 2);
  EXPECT_EQ(s.predicted_leaves, 1);
  EXPECT_DOUBLE_EQ(s.stem_leaf_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.organ_accuracy, 5.0 / 7.0);
  EXPECT_EQ(s.leaves_recovered, 1);  // IoU 3/5 for leaf 2, none for leaf 1
}

TEST(OrganSegmentationScore, BackgroundIsWrongAndTruthBackgroundIsIgnored) {
  // Point 3 (truth leaf) left unlabelled; point 4 (truth leaf) called stem; the last point is
  // truth background and not scored whatever it is called.
  const std::vector<std::uint32_t> truth = {S, S, L1, L1, L1, B};
  const std::vector<std::uint32_t> pred = {S, S, L1, B, S, L2};
  const auto s = scoreOrganSegmentation(truth, pred);
  EXPECT_EQ(s.points, 5u);
  EXPECT_EQ(s.predicted_leaves, 1);  // L2 lies on a background point only
  EXPECT_TRUE(s.leaf_count_exact);
  EXPECT_DOUBLE_EQ(s.stem_leaf_accuracy, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.organ_accuracy, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.unlabelled_fraction, 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.stem_precision, 2.0 / 3.0);
  EXPECT_EQ(s.leaves_recovered, 0);  // IoU 1/3
}

TEST(OrganSegmentationScore, SizeMismatchIsABug) {
  EXPECT_THROW(scoreOrganSegmentation({S}, {S, S}), std::invalid_argument);
}

}  // namespace
}  // namespace phenoarm::core
