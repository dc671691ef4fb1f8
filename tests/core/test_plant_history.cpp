// SPDX-License-Identifier: GPL-3.0-or-later
// A plant's history from the tidy trait table: sessions in day order, heights per day, and
// leaves under identities that survive a leaf missed on one day.
#include "core/plant_history.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/trait_table_builder.h"

namespace phenoarm::core {
namespace {

std::vector<std::vector<std::string>> threeDays() {
  // Out of order on purpose; day 2 (Dec 4) misses leaf 2; another plant in between.
  return testing::TraitTableBuilder()
      .session("s3", "P1", "2026-12-08", "60.0", {{110, 12}, {160, 191}, {150, 6}, {90, 186}})
      .session("s1", "P1", "2026-12-01", "40.0", {{100, 10}, {140, 190}, {120, 5}})
      .session("x1", "P2", "2026-12-01", "45.0", {{90, 100}})
      .session("s2", "P1", "2026-12-04", "", {{105, 11}, {135, 7}, {60, 184}})
      .table();
}

TEST(PlantHistory, SessionsInDayOrderWithTheirHeights) {
  const auto h = plantHistory(threeDays(), "P1");
  ASSERT_TRUE(h) << h.error().message;
  ASSERT_EQ(h->days.size(), 3u);
  EXPECT_EQ(h->days[0].session_id, "s1");
  EXPECT_EQ(h->days[1].session_id, "s2");
  EXPECT_EQ(h->days[2].session_id, "s3");
  // Days count from the batch's first date (Dec 1).
  EXPECT_DOUBLE_EQ(h->days[0].day, 0);
  EXPECT_DOUBLE_EQ(h->days[1].day, 3);
  EXPECT_DOUBLE_EQ(h->days[2].day, 7);
  EXPECT_DOUBLE_EQ(h->days[0].stem_height_mm, 40);
  EXPECT_TRUE(std::isnan(h->days[1].stem_height_mm)) << "an empty cell is a missing value, not zero";
  EXPECT_DOUBLE_EQ(h->days[2].plant_height_mm, 300);
  EXPECT_EQ(h->batch, "b1");
  EXPECT_FALSE(h->days[0].infected.has_value());
}

TEST(PlantHistory, LeavesKeepTheirIdentityWhenOneIsMissedForADay) {
  const auto h = plantHistory(threeDays(), "P1");
  ASSERT_TRUE(h) << h.error().message;
  EXPECT_EQ(h->leaf_identities, 4);
  auto ids = [&](std::size_t d) {
    std::vector<int> out;
    for (const HistoryLeaf& l : h->days[d].leaves) out.push_back(l.identity);
    return out;
  };
  EXPECT_EQ(ids(0), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(ids(1), (std::vector<int>{1, 3, 4})) << "day 2's second leaf is leaf 3 (azimuth 7 next to 5)";
  EXPECT_EQ(ids(2), (std::vector<int>{1, 2, 3, 4}));
  // The leaf's own length follows it: identity 3 is 120 -> 135 -> 150 mm.
  EXPECT_DOUBLE_EQ(h->days[1].leaves[1].length_mm, 135);
  EXPECT_EQ(h->days[1].leaves[1].leaf_index, 2);
}

TEST(PlantHistory, APlantWithoutSessionsIsNotFound) {
  const auto h = plantHistory(threeDays(), "P9");
  ASSERT_FALSE(h);
  EXPECT_EQ(h.error().code, ErrorCode::NotFound);
}

TEST(PlantHistory, AMalformedTableIsRefused) {
  auto table = threeDays();
  table[2].pop_back();
  EXPECT_FALSE(plantHistory(table, "P1"));
}

}  // namespace
}  // namespace phenoarm::core
