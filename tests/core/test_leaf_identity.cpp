// SPDX-License-Identifier: GPL-3.0-or-later
// Leaf identity across days: maize leaves alternate by about 180 degrees of azimuth, so a
// missed or new leaf shows as a break in the alternation that the alignment must find.
#include "core/leaf_identity.h"

#include <gtest/gtest.h>

namespace phenoarm::core {
namespace {

DayLeaves day(std::vector<std::optional<double>> azimuths) {
  return DayLeaves{std::move(azimuths)};
}

using Ids = std::vector<int>;

TEST(LeafIdentity, EveryLeafFoundEveryDayKeepsThePipelinesNumbering) {
  const LeafTracks t = trackLeafIdentities({day({10, 190, 5, 185}), day({14, 195, 2, 180}), day({20, 200, 8, 176})});
  EXPECT_EQ(t.count, 4);
  for (const auto& ids : t.identity) EXPECT_EQ(ids, (Ids{1, 2, 3, 4}));
}

TEST(LeafIdentity, ANewLeafAtTheTopGetsTheNextNumber) {
  const LeafTracks t = trackLeafIdentities({day({10, 190, 5}), day({12, 188, 7, 183})});
  EXPECT_EQ(t.count, 4);
  EXPECT_EQ(t.identity[0], (Ids{1, 2, 3}));
  EXPECT_EQ(t.identity[1], (Ids{1, 2, 3, 4}));
}

TEST(LeafIdentity, ALeafMissedOneDayLeavesTheOthersTheirNumbers) {
  // Day 2 misses leaf 2 (12 and 8 degrees are next to each other: the alternation breaks) and
  // has a new top leaf.
  const LeafTracks t = trackLeafIdentities({day({10, 190, 5, 185}), day({12, 8, 187, 15})});
  EXPECT_EQ(t.count, 5);
  EXPECT_EQ(t.identity[0], (Ids{1, 2, 3, 4}));
  EXPECT_EQ(t.identity[1], (Ids{1, 3, 4, 5}));
}

TEST(LeafIdentity, ALeafFoundLateIsNumberedWhereItSitsOnTheStem) {
  // Day 1 missed the second leaf; day 2 finds it between the first and the third.
  const LeafTracks t = trackLeafIdentities({day({10, 5, 185}), day({12, 190, 7, 186})});
  EXPECT_EQ(t.count, 4);
  EXPECT_EQ(t.identity[0], (Ids{1, 3, 4}));
  EXPECT_EQ(t.identity[1], (Ids{1, 2, 3, 4}));
}

TEST(LeafIdentity, AzimuthsCompareAcrossTheNorthWrap) {
  // 355 and 3 degrees are 8 degrees apart, not 352: the leaves stay matched.
  const LeafTracks t = trackLeafIdentities({day({355, 175}), day({3, 181})});
  EXPECT_EQ(t.count, 2);
  EXPECT_EQ(t.identity[1], (Ids{1, 2}));
}

TEST(LeafIdentity, UnknownAzimuthsStillMatchInOrder) {
  const LeafTracks t = trackLeafIdentities({day({10, std::nullopt, 5}), day({std::nullopt, 190, 6})});
  EXPECT_EQ(t.count, 3);
  EXPECT_EQ(t.identity[1], (Ids{1, 2, 3}));
}

TEST(LeafIdentity, DaysWithoutLeavesKeepTheTracks) {
  const LeafTracks t = trackLeafIdentities({day({10, 190}), day({}), day({11, 192})});
  EXPECT_EQ(t.count, 2);
  EXPECT_TRUE(t.identity[1].empty());
  EXPECT_EQ(t.identity[2], (Ids{1, 2}));
  EXPECT_EQ(trackLeafIdentities({}).count, 0);
}

}  // namespace
}  // namespace phenoarm::core
