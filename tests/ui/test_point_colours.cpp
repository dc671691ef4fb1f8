// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/point_colours.h"

#include <set>

#include <gtest/gtest.h>

namespace phenoarm::ui {
namespace {

SceneCloud cloudWithHeights(const std::vector<float>& z) {
  SceneCloud cloud;
  for (float h : z) {
    cloud.points_base.emplace_back(0.0f, 0.0f, h);
    cloud.view_index.push_back(0);
  }
  return cloud;
}

void expectNear(const Rgb& actual, const Rgb& expected, int tolerance) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], tolerance) << "channel " << c;
}

TEST(PaletteColour, FirstNineAreDistinctThenCycle) {
  std::set<Rgb> seen;
  for (std::size_t i = 0; i < 9; ++i) seen.insert(paletteColour(i));
  EXPECT_EQ(seen.size(), 9u);  // nine palette entries, no repeats
  EXPECT_EQ(paletteColour(9), paletteColour(0));
}

TEST(HeightColour, EndsAreViridisEndsAndClamped) {
  // Viridis' first and last colours, the documented ends of the map.
  EXPECT_EQ(heightColour(0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(heightColour(1.0), (Rgb{253, 231, 37}));
  EXPECT_EQ(heightColour(-3.0), heightColour(0.0));
  EXPECT_EQ(heightColour(7.0), heightColour(1.0));
}

TEST(HeightColour, InterpolatesLinearlyBetweenStops) {
  // t = 0.125 is halfway between the stops at 0 and 0.25: (68+59)/2, (1+82)/2, (84+139)/2,
  // i.e. 63.5, 41.5, 111.5, rounded half away from zero.
  EXPECT_EQ(heightColour(0.125), (Rgb{64, 42, 112}));
}

TEST(LabelColour, BackgroundStemAndLeavesDiffer) {
  const Rgb background = labelColour(core::kLabelBackground);
  const Rgb stem = labelColour(core::kLabelStem);
  EXPECT_NE(background, stem);
  EXPECT_EQ(labelColour(core::leafLabel(1)), paletteColour(0));
  EXPECT_EQ(labelColour(core::leafLabel(2)), paletteColour(1));
  EXPECT_NE(labelColour(core::leafLabel(1)), background);
  EXPECT_NE(labelColour(core::leafLabel(1)), stem);
  // 50 is neither stem nor leaf (leaves start above 100): shown as background.
  EXPECT_EQ(labelColour(50), background);
}

TEST(ColourPoints, ByViewUsesThePaletteOfEachPointsView) {
  SceneCloud cloud = cloudWithHeights({0.0f, 0.0f, 0.0f});
  cloud.view_index = {0, 2, 1};
  const auto colours = colourPoints(cloud, ColourMode::View);
  ASSERT_EQ(colours.size(), 3u);
  EXPECT_EQ(colours[0], paletteColour(0));
  EXPECT_EQ(colours[1], paletteColour(2));
  EXPECT_EQ(colours[2], paletteColour(1));
}

TEST(ColourPoints, ByHeightSpansPercentilesOfZ) {
  std::vector<float> z;
  for (int i = 0; i <= 100; ++i) z.push_back(0.01f * static_cast<float>(i));
  z.push_back(50.0f);  // one stray point far above: must not flatten the map
  const auto colours = colourPoints(cloudWithHeights(z), ColourMode::Height);
  // 102 values: the 1st and 99th percentile are z[1] = 0.01 and z[99] = 0.99, so 0 and
  // 0.01 map to the low end, 0.50 to t = 0.5 (the middle stop), 1.0 and 50 to the top.
  expectNear(colours[0], heightColour(0.0), 0);
  expectNear(colours[50], Rgb{33, 145, 140}, 2);
  expectNear(colours[100], heightColour(1.0), 0);
  expectNear(colours[101], heightColour(1.0), 0);
}

TEST(HeightRange, UsesOnlyPointsInsideTheCropBox) {
  std::vector<float> z;
  for (int i = 0; i <= 100; ++i) z.push_back(0.01f * static_cast<float>(i));
  SceneCloud cloud = cloudWithHeights(z);
  for (int i = 0; i < 50; ++i) {  // a tall wall outside the box, at x = 5 m
    cloud.points_base.emplace_back(5.0f, 0.0f, 3.0f * static_cast<float>(i) / 49.0f);
    cloud.view_index.push_back(0);
  }
  cloud.workspace.crop_min_base = Eigen::Vector3d(-1.0, -1.0, -1.0);
  cloud.workspace.crop_max_base = Eigen::Vector3d(1.0, 1.0, 2.0);
  const auto [lo, hi] = heightRange(cloud);
  // Inside the box are the 101 heights 0..1; their 1st and 99th percentiles are sorted[1]
  // and sorted[99], 0.01 and 0.99. The wall's 3 m would have raised the top.
  EXPECT_NEAR(lo, 0.01f, 1e-6f);
  EXPECT_NEAR(hi, 0.99f, 1e-6f);
  cloud.workspace = core::Workspace{};  // no box: all 151 points count
  EXPECT_GT(heightRange(cloud).second, 2.0f);
}

TEST(ColourPoints, ByTruthLabelWithoutLabelsIsAllBackground) {
  const auto colours = colourPoints(cloudWithHeights({0.0f, 1.0f}), ColourMode::TruthLabel);
  ASSERT_EQ(colours.size(), 2u);
  EXPECT_EQ(colours[0], labelColour(core::kLabelBackground));
  EXPECT_EQ(colours[1], labelColour(core::kLabelBackground));
}

TEST(ColourPoints, ByTruthLabelUsesEachPointsLabel) {
  SceneCloud cloud = cloudWithHeights({0.0f, 0.0f, 0.0f});
  cloud.labels = {core::kLabelStem, core::leafLabel(3), core::kLabelBackground};
  const auto colours = colourPoints(cloud, ColourMode::TruthLabel);
  EXPECT_EQ(colours[0], labelColour(core::kLabelStem));
  EXPECT_EQ(colours[1], labelColour(core::leafLabel(3)));
  EXPECT_EQ(colours[2], labelColour(core::kLabelBackground));
}

TEST(LeafColour, IsTheLabelColourOfTheLeaf) {
  // The table's swatch and the 3D view use the same function, so this pins them together.
  EXPECT_EQ(leafColour(1), labelColour(core::leafLabel(1)));
  EXPECT_EQ(leafColour(4), paletteColour(3));
}

TEST(DimmedColour, ThreeQuartersOfTheWayToDarkGrey) {
  // 0.25 * 255 + 0.75 * 40 = 93.75 -> 94; 0.25 * 0 + 0.75 * 42 = 31.5 -> 32 (half away from
  // zero); 0.25 * 100 + 0.75 * 48 = 61.
  EXPECT_EQ(dimmedColour(Rgb{255, 0, 100}), (Rgb{94, 32, 61}));
}

TEST(SegmentedColours, LabelColoursAndDimmingAllButTheHighlightedLeaf) {
  const core::LabelledCloud cloud{{0, 0, 0, core::kLabelStem},
                                  {0, 0, 0, core::leafLabel(1)},
                                  {0, 0, 0, core::leafLabel(2)},
                                  {0, 0, 0, core::kLabelBackground}};
  const auto plain = segmentedColours(cloud);
  ASSERT_EQ(plain.size(), 4u);
  for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(plain[i], labelColour(cloud[i].label)) << i;
  const auto lit = segmentedColours(cloud, 2);
  EXPECT_EQ(lit[0], dimmedColour(labelColour(core::kLabelStem)));
  EXPECT_EQ(lit[1], dimmedColour(leafColour(1)));
  EXPECT_EQ(lit[2], leafColour(2));
  EXPECT_EQ(lit[3], dimmedColour(labelColour(core::kLabelBackground)));
}

}  // namespace
}  // namespace phenoarm::ui
