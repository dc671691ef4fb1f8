// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_colour_channel.h"

#include <gtest/gtest.h>

#include "core/glcm.h"
#include "core/haralick_features.h"
#include "core/texture_windows.h"

using phenoarm::core::ColourChannel;
using phenoarm::core::Image8;

namespace {

// Green (60, 150, 60) and yellow-green (140, 113, 40) have the same 8-bit luma, 113, in
// OpenCV's RGB2GRAY ((4899 R + 9617 G + 1868 B + 8192) >> 14: 1856762 >> 14 and
// 1855493 >> 14): a chlorotic streak that grey cannot see.
constexpr std::uint8_t kGreen[3] = {60, 150, 60};
constexpr std::uint8_t kStreak[3] = {140, 113, 40};

// 64 x 64 leaf; with streaks, rows y % 8 < 3 are yellow-green (stripes along x, the veins).
Image8 leafImage(bool streaks) {
  Image8 img = Image8::zeros(64, 64, 3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = streaks && y % 8 < 3 ? kStreak[c] : kGreen[c];
  return img;
}

// The whole image is leaf, long axis along x.
phenoarm::core::LeafImageSegmentation wholeLeaf() {
  phenoarm::core::LeafImageSegmentation s;
  s.mask = Image8::zeros(64, 64, 1);
  for (auto& v : s.mask.pixels) v = 255;
  s.area_px = 64 * 64;
  s.centroid_x = s.centroid_y = 31.5;
  return s;
}

// GLCM contrast (32 levels, distance 1) of an 8-bit window at angle index a (0: along x,
// 2: across, 90 deg).
double contrast(const Image8& grey, const Image8& mask, std::size_t a) {
  auto levels = phenoarm::core::quantiseGrey(grey, 32);
  EXPECT_TRUE(levels.ok());
  auto g = phenoarm::core::computeGlcm(*levels, {}, &mask);
  EXPECT_TRUE(g.ok());
  return phenoarm::core::haralickFeatures(*g, 0, a).contrast;
}

}  // namespace

TEST(LeafColourChannel, EqualLumaStreaksShowInTheColourChannelNotInGrey) {
  phenoarm::core::TextureWindowParams p;
  p.layout = phenoarm::core::WindowLayout::Centre;
  p.side_px = 48;
  const auto seg = wholeLeaf();
  // b* is left out: these two colours differ little in yellowness (both about +50).
  for (const ColourChannel channel : {ColourChannel::Greenness, ColourChannel::Hue,
                                      ColourChannel::LabA, ColourChannel::Saturation}) {
    SCOPED_TRACE(phenoarm::core::colourChannelName(channel));
    double across[2], along[2], grey_across[2];
    for (const bool streaks : {false, true}) {
      const Image8 rgb = leafImage(streaks);
      const auto values = phenoarm::core::computeColourChannel(rgb, channel);
      auto w = phenoarm::core::extractTextureWindows(rgb, seg, p, &values);
      ASSERT_TRUE(w.ok()) << w.error().message;
      ASSERT_EQ(w->size(), 1u);
      const auto& win = w->front();
      ASSERT_EQ(win.channel.size(), 48u * 48u);
      const Image8 grey = phenoarm::core::colourWindowToGrey(
          win.channel, win.mask, phenoarm::core::colourChannelSpan(channel));
      across[streaks] = contrast(grey, win.mask, 2);
      along[streaks] = contrast(grey, win.mask, 0);
      grey_across[streaks] = contrast(win.grey, win.mask, 2);
    }
    // Grey: one value (113) everywhere in both windows, so one GLCM cell and no contrast.
    EXPECT_EQ(grey_across[0], 0.0);
    EXPECT_EQ(grey_across[1], 0.0);
    // Colour channel: the uniform leaf is one value too. The streaky window (image rows
    // 8..55) has 11 edges in its 47 rows of vertical pairs, each of at least 6 of 32 levels
    // (saturation, the smallest: 0.60 -> 0.71 is 0.114 of a 0.6 span, 49 grey values, level
    // 16 -> 22; the others clamp the streak to level 0): contrast >= 36 * 11/47 across, and
    // none along the stripes.
    EXPECT_EQ(across[0], 0.0);
    EXPECT_GE(across[1], 36.0 * 11 / 47 - 1e-9);
    EXPECT_EQ(along[1], 0.0);
  }
}

TEST(LeafColourChannel, WindowToGreyCentresOnTheLeafMedianAndClamps) {
  Image8 mask = Image8::zeros(5, 1, 1);
  for (int x = 0; x < 4; ++x) mask.at(x, 0) = 255;  // the last pixel is background
  const std::vector<float> values = {0.5f, 0.5f, 0.6f, 0.5f, 9.0f};
  const Image8 g = phenoarm::core::colourWindowToGrey(values, mask, 0.3);
  // Median of the leaf's {0.5, 0.5, 0.5, 0.6} is 0.5 -> 128 (the background's 9 is ignored);
  // 0.6 is 0.1 of a 0.3 span over 256 values: 128 + 85.3 -> 213; 9 clamps to 255.
  EXPECT_EQ(g.at(0, 0), 128);
  EXPECT_EQ(g.at(2, 0), 213);
  EXPECT_EQ(g.at(4, 0), 255);
}

TEST(LeafColourChannel, GreennessByHandAndNamesRoundTrip) {
  Image8 rgb = Image8::zeros(2, 1, 3);
  rgb.at(0, 0, 0) = 60;
  rgb.at(0, 0, 1) = 150;
  rgb.at(0, 0, 2) = 90;  // 150 / 300
  const auto g = phenoarm::core::computeColourChannel(rgb, ColourChannel::Greenness);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_FLOAT_EQ(g[0], 0.5f);
  EXPECT_FLOAT_EQ(g[1], 1.0f / 3.0f);  // black: the grey point, not a division by zero
  EXPECT_TRUE(phenoarm::core::computeColourChannel(rgb, ColourChannel::None).empty());
  for (const ColourChannel c : phenoarm::core::colourChannels())
    EXPECT_EQ(phenoarm::core::colourChannelFromName(phenoarm::core::colourChannelName(c)), c);
  EXPECT_EQ(phenoarm::core::colourChannelFromName("none"), ColourChannel::None);
  EXPECT_FALSE(phenoarm::core::colourChannelFromName("Greenness").has_value());
}
