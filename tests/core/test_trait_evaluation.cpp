// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_evaluation.h"

#include <gtest/gtest.h>

namespace phenoarm::core {
namespace {

LeafTruth truthLeaf(int index, double length, Eigen::Vector3d base, Eigen::Vector3d center) {
  LeafTruth leaf;
  leaf.index = index;
  leaf.length_m = length;
  leaf.width_m = 0.02;
  leaf.area_m2 = 0.002;
  leaf.base_base = base;
  leaf.center_base = center;
  return leaf;
}

LeafTraits measuredLeaf(int index, double length, Eigen::Vector3d base, Eigen::Vector3d center) {
  LeafTraits leaf;
  leaf.index = index;
  leaf.length_m = length;
  leaf.base_base = base;
  leaf.center_base = center;
  return leaf;
}

TEST(TraitEvaluation, MatchesLeavesByPositionNotByIndex) {
  PlantTruth truth;
  truth.leaf_count = 2;
  truth.stem_height_m = 0.10;
  truth.plant_height_m = 0.30;
  truth.stem_diameter_m = 0.008;
  truth.leaves = {truthLeaf(1, 0.10, {0.8, 0, 0.15}, {0.85, 0, 0.18}),
                  truthLeaf(2, 0.20, {0.8, 0, 0.22}, {0.70, 0, 0.26})};
  PlantTraits measured;
  measured.leaf_count = 3;
  measured.stem_height_m = 0.11;
  measured.stem_diameter_m = 0.0095;
  // Numbered differently, slightly displaced, plus one leaf far from any truth leaf.
  measured.leaves = {measuredLeaf(1, 0.19, {0.8, 0, 0.215}, {0.71, 0, 0.255}),
                     measuredLeaf(2, 0.105, {0.8, 0, 0.152}, {0.851, 0, 0.182}),
                     measuredLeaf(3, 0.05, {0.5, 0.3, 0.5}, {0.5, 0.3, 0.5})};
  const PlantEvaluation e = evaluatePlant(measured, truth);
  ASSERT_EQ(e.matches.size(), 2u);
  EXPECT_EQ(e.missed_leaves, 0);
  EXPECT_EQ(e.spurious_leaves, 1);
  for (const LeafMatch& m : e.matches) {
    // Truth leaf 1 (0.10 m) pairs with measured 2 (0.105 m): 5 %; truth 2 with measured 1: 5 %.
    EXPECT_EQ(m.truth_index == 1 ? 2 : 1, m.measured_index);
    EXPECT_NEAR(*m.length_error_pct, 5.0, 1e-9);
    EXPECT_FALSE(m.width_error_pct.has_value());  // not measured: no error, not a 100 % one
  }
  EXPECT_NEAR(*e.stem_height_error_pct, 10.0, 1e-9);
  EXPECT_FALSE(e.plant_height_error_pct.has_value());
  EXPECT_NEAR(*e.stem_diameter_error_mm, 1.5, 1e-9);
}

TEST(TraitEvaluation, SummaryStatistics) {
  // Sorted 1 2 3 4 10: median 3, mean 4, p75 at position 3 -> 4, max 10.
  const ErrorSummary s = summarise({10, 1, 3, 2, 4});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.p75, 4.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_EQ(summarise({}).count, 0u);
}

TEST(TraitEvaluation, AggregateCountsRecallAndExactLeafCounts) {
  PlantEvaluation a;
  a.truth_leaf_count = 4;
  a.measured_leaf_count = 4;
  a.matches.resize(4);
  PlantEvaluation b;
  b.truth_leaf_count = 4;
  b.measured_leaf_count = 3;
  b.matches.resize(2);
  b.missed_leaves = 2;
  b.spurious_leaves = 1;
  const AccuracyReport r = aggregate({a, b});
  EXPECT_DOUBLE_EQ(r.leaf_count_exact_rate, 0.5);  // one plant of two
  EXPECT_DOUBLE_EQ(r.leaf_recall, 6.0 / 8.0);      // 6 of 8 truth leaves matched
  EXPECT_EQ(r.spurious_leaves, 1u);
  EXPECT_NE(formatAccuracyReport(r, "test").find("leaf recall 75.0 %"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::core
