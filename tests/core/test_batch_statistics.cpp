// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/batch_statistics.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace phenoarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(BatchStatistics, EvenSampleByHand) {
  auto s = summarise({4, 1, 3, 2});
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->count, 4u);
  EXPECT_EQ(s->missing, 0u);
  EXPECT_DOUBLE_EQ(s->min, 1);
  EXPECT_DOUBLE_EQ(s->max, 4);
  EXPECT_DOUBLE_EQ(s->range, 3);
  EXPECT_DOUBLE_EQ(s->mean, 2.5);
  // Squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5, over n - 1 = 3.
  EXPECT_DOUBLE_EQ(s->sd, std::sqrt(5.0 / 3.0));
  // Type 7 (numpy's default): h = 3p; q1 at h = 0.75 -> 1 + 0.75, median at 1.5 -> 2.5,
  // q3 at 2.25 -> 3 + 0.25. numpy.percentile([1,2,3,4], [25,50,75]) = [1.75, 2.5, 3.25].
  EXPECT_DOUBLE_EQ(s->q1, 1.75);
  EXPECT_DOUBLE_EQ(s->median, 2.5);
  EXPECT_DOUBLE_EQ(s->q3, 3.25);
}

TEST(BatchStatistics, OddSampleQuartilesAreOrderStatistics) {
  // n = 5: h = 4p falls on whole indices 1, 2, 3 -> the 2nd, 3rd and 4th sorted values.
  auto s = summarise({50, 10, 40, 20, 30});
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->q1, 20);
  EXPECT_DOUBLE_EQ(s->median, 30);
  EXPECT_DOUBLE_EQ(s->q3, 40);
  EXPECT_DOUBLE_EQ(s->sd, std::sqrt(250.0));  // deviations 400+100+0+100+400 = 1000, / 4
}

TEST(BatchStatistics, MissingValuesAreLeftOutAndCounted) {
  auto s = summarise({3, kNaN, 1, 2, kNaN});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->count, 3u);
  EXPECT_EQ(s->missing, 2u);
  EXPECT_DOUBLE_EQ(s->mean, 2);  // (1 + 2 + 3) / 3: the NaNs do not poison the mean
  EXPECT_DOUBLE_EQ(s->sd, 1);    // deviations 1 + 0 + 1 = 2, / 2
  EXPECT_DOUBLE_EQ(s->median, 2);
  std::size_t binned = 0;
  for (auto c : s->histogram.counts) binned += c;
  EXPECT_EQ(binned, 3u);
}

TEST(BatchStatistics, OneValueHasNoStandardDeviation) {
  auto s = summarise({7.5});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->count, 1u);
  EXPECT_DOUBLE_EQ(s->median, 7.5);
  EXPECT_DOUBLE_EQ(s->q1, 7.5);
  EXPECT_DOUBLE_EQ(s->range, 0);
  EXPECT_TRUE(std::isnan(s->sd));  // n - 1 = 0
}

TEST(BatchStatistics, AllMissingGivesNaNNotZero) {
  auto s = summarise({kNaN, kNaN});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->count, 0u);
  EXPECT_EQ(s->missing, 2u);
  EXPECT_TRUE(std::isnan(s->mean));
  EXPECT_TRUE(std::isnan(s->min));
  EXPECT_TRUE(std::isnan(s->median));
  EXPECT_TRUE(s->histogram.counts.empty());
}

TEST(BatchStatistics, InfiniteValueIsAnError) {
  auto s = summarise({1, std::numeric_limits<double>::infinity()});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("value 2"), std::string::npos) << s.error().message;
}

TEST(BatchStatistics, LargeOffsetKeepsPrecision) {
  // 1e9 + {1, 2, 3}: sd 1 exactly; a one-pass sum of squares would lose it to cancellation.
  auto s = summarise({1e9 + 1, 1e9 + 2, 1e9 + 3});
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->sd, 1.0);
}

TEST(Histogram, BinCountFollowsNumpy) {
  // numpy.histogram([0,1,2,3,4], bins=4) -> edges 0..4, counts [1, 1, 1, 2]: the last bin is
  // closed, so the maximum 4 joins 3 there.
  auto h = computeHistogram({0, 1, 2, 3, 4}, {4, 0.0, std::nullopt});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->edges, (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(h->counts, (std::vector<std::size_t>{1, 1, 1, 2}));
}

TEST(Histogram, ConstantSampleGetsUnitRangeAroundIt) {
  // numpy.histogram([5,5], bins=2) -> edges [4.5, 5, 5.5], counts [0, 2].
  auto h = computeHistogram({5, 5}, {2, 0.0, std::nullopt});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->edges, (std::vector<double>{4.5, 5, 5.5}));
  EXPECT_EQ(h->counts, (std::vector<std::size_t>{0, 2}));
}

TEST(Histogram, FixedRangeCountsOutsideValuesApart) {
  auto h = computeHistogram({-1, 0, 0.5, 1, 2}, {2, 0.0, std::make_pair(0.0, 1.0)});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->counts,
            (std::vector<std::size_t>{1, 2}));  // [0, 0.5) holds 0; [0.5, 1] holds 0.5, 1
  EXPECT_EQ(h->below, 1u);
  EXPECT_EQ(h->above, 1u);
}

TEST(Histogram, BinWidthUsesAGridAnchoredAtZero) {
  // Width 1: -1.5 in [-2, -1), -0.5 in [-1, 0), 0.5 and 0.99 in [0, 1), 1 in [1, 2).
  auto h = computeHistogram({-1.5, -0.5, 0.5, 0.99, 1}, {10, 1.0, std::nullopt});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->edges, (std::vector<double>{-2, -1, 0, 1, 2}));
  EXPECT_EQ(h->counts, (std::vector<std::size_t>{1, 1, 2, 1}));
}

TEST(Histogram, EveryValueLiesInsideTheBinItIsCountedIn) {
  // Width 0.1 is not a binary fraction: v / w rounds across edges, which must not misplace a
  // value. Checked by recounting every value against the reported edges.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> tenth(0, 200);
  std::vector<double> v;
  for (int i = 0; i < 500; ++i) v.push_back(tenth(rng) * 0.1);  // many values right on edges
  auto h = computeHistogram(v, {10, 0.1, std::nullopt});
  ASSERT_TRUE(h.ok());
  std::vector<std::size_t> recount(h->counts.size(), 0);
  for (double x : v) {
    ASSERT_GE(x, h->edges.front());
    ASSERT_LT(x, h->edges.back());
    for (std::size_t i = 0; i < h->counts.size(); ++i) {
      if (x >= h->edges[i] && x < h->edges[i + 1]) ++recount[i];
    }
  }
  EXPECT_EQ(recount, h->counts);
}

TEST(Histogram, BadParametersAreErrors) {
  EXPECT_FALSE(computeHistogram({1, 2}, {0, 0.0, std::nullopt}).ok());
  EXPECT_FALSE(computeHistogram({1, 2}, {10, -1.0, std::nullopt}).ok());
  EXPECT_FALSE(computeHistogram({1, 2}, {10, 0.0, std::make_pair(1.0, 1.0)}).ok());
  auto tiny = computeHistogram({0, 1e6}, {10, 1e-3, std::nullopt});  // 1e9 bins
  ASSERT_FALSE(tiny.ok());
  EXPECT_NE(tiny.error().message.find("wider"), std::string::npos);
}

TEST(BatchStatistics, GroupsByBatchAndTreatmentInSortedOrder) {
  const std::vector<GroupedValue> values = {
      {"2", "mock", 10}, {"1", "inoculated", 4}, {"1", "mock", 1},  {"1", "inoculated", 6},
      {"1", "mock", 3},  {"1", "mock", kNaN},    {"2", "mock", 30},
  };
  auto groups = computeBatchStatistics(values);
  ASSERT_TRUE(groups.ok());
  ASSERT_EQ(groups->size(), 3u);
  EXPECT_EQ((*groups)[0].batch, "1");
  EXPECT_EQ((*groups)[0].treatment, "inoculated");
  EXPECT_DOUBLE_EQ((*groups)[0].stats.mean, 5);  // (4 + 6) / 2
  EXPECT_EQ((*groups)[1].treatment, "mock");
  EXPECT_EQ((*groups)[1].stats.count, 2u);
  EXPECT_EQ((*groups)[1].stats.missing, 1u);
  EXPECT_DOUBLE_EQ((*groups)[1].stats.mean, 2);  // (1 + 3) / 2
  EXPECT_EQ((*groups)[2].batch, "2");
  EXPECT_DOUBLE_EQ((*groups)[2].stats.range, 20);
}

TEST(BatchStatistics, GroupErrorNamesTheGroup) {
  auto groups = computeBatchStatistics({{"7", "mock", std::numeric_limits<double>::infinity()}});
  ASSERT_FALSE(groups.ok());
  EXPECT_NE(groups.error().message.find("batch '7', treatment 'mock'"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::core
