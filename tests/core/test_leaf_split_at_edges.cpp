// SPDX-License-Identifier: GPL-3.0-or-later
// LeafSegmentationParams::split_at_edges: the target leaf in focus at the image centre is
// separated from a darker, blurred leaf that touches it in the image.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "core/leaf_image_segmentation.h"

using phenoarm::core::Image8;
using phenoarm::core::LeafSegmentationParams;
using phenoarm::core::segmentLeafImage;

namespace {

constexpr int kW = 300, kH = 200;
// Target: a sharp vertical band x in [130, 170), y in [10, 190) through the centre, 7200 px.
constexpr long kTargetArea = 40L * 180;

// The target band, a pale 5 x 24 px dash inside it (a streak: its edges must not cut the
// leaf), and beside it a darker green leaf x in [170, 280), y in [100, 190) whose outer edge
// fades over 10 px into the background like a defocused leaf, but which meets the band in a
// sharp step (the target's in-focus margin): grey ~113 against ~71.
Image8 touchingLeaves() {
  Image8 img = Image8::zeros(kW, kH, 3);
  const double bg[3] = {40, 38, 36}, dark[3] = {35, 95, 30};
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      double rgb[3] = {bg[0], bg[1], bg[2]};
      // Distance inside the dark leaf from its outer (right, top, bottom) edges.
      const double inside = std::min({280.0 - x, y - 100.0, 190.0 - y});
      if (x >= 170 && inside > -10) {
        const double a = std::clamp((inside + 10) / 20, 0.0, 1.0);  // soft outer edge
        for (int c = 0; c < 3; ++c) rgb[c] = bg[c] + (dark[c] - bg[c]) * a;
      }
      if (x >= 130 && x < 170 && y >= 10 && y < 190) {
        const bool dash = x >= 140 && x < 145 && y >= 60 && y < 84;
        rgb[0] = dash ? 118 : 70;
        rgb[1] = dash ? 162 : 150;
        rgb[2] = dash ? 72 : 40;
      }
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = static_cast<std::uint8_t>(std::lround(rgb[c]));
    }
  }
  return img;
}

}  // namespace

TEST(LeafSplitAtEdges, SeparatesTheTargetFromATouchingBlurredLeaf) {
  const Image8 img = touchingLeaves();
  auto plain = segmentLeafImage(img);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  // One green region: the band and most of the 110 x 90 px dark leaf.
  EXPECT_GT(plain->area_px, kTargetArea + 8000);

  LeafSegmentationParams split;
  split.split_at_edges = true;
  auto cut = segmentLeafImage(img, split);
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  // The band alone, within the few px the 3 px opening takes from its corners and the regrown
  // edge band (edge_width_px) adds or leaves.
  EXPECT_NEAR(static_cast<double>(cut->area_px), static_cast<double>(kTargetArea), 400.0);
  EXPECT_EQ(cut->mask.at(150, 100), 255);
  EXPECT_EQ(cut->mask.at(142, 70), 255);  // the dash is leaf (its outline is filled in)
  EXPECT_EQ(cut->mask.at(220, 150), 0);   // the dark leaf is not
  // So the axis is the band's (vertical, pi/2), not tilted towards the dark leaf.
  EXPECT_NEAR(std::abs(cut->axis_angle_rad), M_PI / 2, 0.02);
  EXPECT_GT(std::abs(std::abs(plain->axis_angle_rad) - M_PI / 2), 0.05);
}

// A leaf without a neighbour loses nothing to the cut.
TEST(LeafSplitAtEdges, ALoneLeafIsKeptWhole) {
  Image8 img = touchingLeaves();
  for (int y = 0; y < kH; ++y)
    for (int x = 170; x < kW; ++x)
      for (int c = 0; c < 3; ++c)
        img.at(x, y, c) = static_cast<std::uint8_t>(c == 0 ? 40 : c == 1 ? 38 : 36);
  auto plain = segmentLeafImage(img);
  LeafSegmentationParams split;
  split.split_at_edges = true;
  auto cut = segmentLeafImage(img, split);
  ASSERT_TRUE(plain.ok() && cut.ok());
  EXPECT_EQ(cut->area_px, plain->area_px);
}
