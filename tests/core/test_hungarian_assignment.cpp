// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/hungarian_assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace phenoarm::core {
namespace {

double total(const std::vector<std::vector<double>>& w, const std::vector<int>& a) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] >= 0) s += w[i][static_cast<std::size_t>(a[i])];
  }
  return s;
}

TEST(HungarianAssignment, BeatsGreedyWhereGreedyFails) {
  // Greedy takes the 10 and is left with 0 + 1 = 11; the optimum pairs the two 9s: 19.
  const std::vector<std::vector<double>> w = {{10, 9, 0}, {9, 0, 0}, {0, 0, 1}};
  const auto a = maxWeightAssignment(w);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(total(w, a), 19);
}

TEST(HungarianAssignment, RectangularLeavesExtraRowsUnassigned) {
  const std::vector<std::vector<double>> tall = {{1, 0}, {5, 0}, {0, 3}};
  EXPECT_EQ(maxWeightAssignment(tall), (std::vector<int>{-1, 0, 1}));
  const std::vector<std::vector<double>> wide = {{0, 2, 7}, {4, 0, 6}};
  EXPECT_EQ(maxWeightAssignment(wide), (std::vector<int>{2, 0}));
  EXPECT_TRUE(maxWeightAssignment({}).empty());
}

TEST(HungarianAssignment, MatchesExhaustiveSearchOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 50);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<std::vector<double>> w(5, std::vector<double>(5));
    for (auto& r : w) {
      for (double& x : r) x = value(rng);
    }
    std::vector<int> perm(5);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 0;
    do best = std::max(best, total(w, perm));
    while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_DOUBLE_EQ(total(w, maxWeightAssignment(w)), best) << "trial " << trial;
  }
}

TEST(HungarianAssignment, RaggedRowsAreABug) {
  EXPECT_THROW(maxWeightAssignment({{1, 2}, {3}}), std::invalid_argument);
}

}  // namespace
}  // namespace phenoarm::core
