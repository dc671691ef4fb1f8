// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_colour_anomaly.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "core/leaf_colour_channel.h"

using phenoarm::core::ColourChannel;
using phenoarm::core::computeColourChannel;
using phenoarm::core::Image8;
using phenoarm::core::leafColourAnomalyFeatures;
using phenoarm::core::leafColourAnomalyNames;

namespace {

constexpr int kW = 240, kH = 160;
// The simulated DSLR's healthy blade and a mild streak (a third of the way to its chlorotic
// colour, colourChannelSpan's figures): hue 101.9 and 89.3 deg, 0.28 of the 45 deg span apart.
constexpr std::uint8_t kGreen[3] = {89, 149, 63};
constexpr std::uint8_t kPale[3] = {118, 162, 72};

// Column indices, in leafColourAnomalyNames's order.
constexpr std::size_t kFracPale20 = 1, kFracDark20 = 4, kP99 = 7;

struct Leaf {
  Image8 rgb;
  Image8 mask;
};

// A 200 x 100 px leaf on a dark background, with a deterministic +-2 grey-level dither (as
// sensor noise) and, optionally, `dashes` pale dashes 24 x 5 px (along x, as streaks run
// along the veins) spread over it; `hue_ramp` tilts the green slowly from left to right
// (up to this many grey levels of red over the leaf's length).
Leaf makeLeaf(int dashes, int hue_ramp = 0) {
  Leaf out{Image8::zeros(kW, kH, 3), Image8::zeros(kW, kH, 1)};
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const bool leaf = x >= 20 && x < 220 && y >= 30 && y < 130;
      std::uint8_t rgb[3] = {30, 30, 30};
      if (leaf) {
        bool pale = false;
        for (int k = 0; k < dashes; ++k) {
          const int dx = 30 + (k * 53) % 160, dy = 40 + (k * 37) % 80;
          pale = pale || (x >= dx && x < dx + 24 && y >= dy && y < dy + 5);
        }
        for (int c = 0; c < 3; ++c) rgb[c] = pale ? kPale[c] : kGreen[c];
        rgb[0] = static_cast<std::uint8_t>(rgb[0] + hue_ramp * (x - 20) / 200);
        out.mask.at(x, y) = 255;
      }
      for (int c = 0; c < 3; ++c) {
        const int dither = ((x * 7 + y * 13 + c * 3) % 5) - 2;
        out.rgb.at(x, y, c) = static_cast<std::uint8_t>(std::clamp(rgb[c] + dither, 0, 255));
      }
    }
  }
  return out;
}

// A frac_* column back to the share of pixels (the column is log10(share + 0.001)).
double share(double column) {
  return std::pow(10.0, column) - 0.001;
}

std::vector<double> features(const Leaf& leaf, ColourChannel c = ColourChannel::Hue) {
  auto f = leafColourAnomalyFeatures(computeColourChannel(leaf.rgb, c), leaf.mask, c);
  EXPECT_TRUE(f.ok()) << f.error().message;
  return f.ok() ? *f : std::vector<double>(leafColourAnomalyNames(c).size(), 0.0);
}

}  // namespace

TEST(LeafColourAnomaly, NamesOneColumnPerFeature) {
  const auto names = leafColourAnomalyNames(ColourChannel::Hue);
  ASSERT_EQ(names.size(), 8u);
  EXPECT_EQ(names[kFracPale20], "leaf_hue:frac_pale_20");
  EXPECT_EQ(names[kP99], "leaf_hue:p99");
  EXPECT_TRUE(leafColourAnomalyNames(ColourChannel::None).empty());
  EXPECT_EQ(features(makeLeaf(0)).size(), names.size());
}

// Eight dashes of 24 x 5 px, 0.28 span paler, cover 960 of the 20 000 leaf pixels (4.8 %, a
// mild leaf's streak share): the share of pixels more than 0.2 span paler is their smoothed
// cores (~4 of the 5 px across, so ~3.9 % of the eroded leaf), and the 99th percentile sits
// on them (~0.28); a uniform green leaf has neither, its dither moving the hue by less than
// 3 deg (0.06 span) before smoothing.
TEST(LeafColourAnomaly, SparsePaleDashesStandOutOfAUniformLeaf) {
  const auto uniform = features(makeLeaf(0));
  const auto dashed = features(makeLeaf(8));
  EXPECT_LT(share(uniform[kFracPale20]), 0.001);
  EXPECT_GT(share(dashed[kFracPale20]), 0.02);
  EXPECT_LT(share(dashed[kFracPale20]), 0.06);
  EXPECT_LT(uniform[kP99], 0.1);
  EXPECT_GT(dashed[kP99], 0.2);
  // Pale is one-sided: the dashes do not count as darker-than-the-leaf.
  EXPECT_LT(share(dashed[kFracDark20]), 0.005);
}

// The reference is the leaf about each pixel, not one median: a slow drift of colour along
// the leaf (here ~12 deg of hue over 200 px) is not taken for streaks.
TEST(LeafColourAnomaly, ASlowColourDriftIsNotAnAnomaly) {
  const auto drift = features(makeLeaf(0, 30));
  EXPECT_LT(share(drift[kFracPale20]), 0.001);
  EXPECT_LT(drift[kP99], 0.1);
}

// Greenness falls and b* rises towards yellow: both see the dashes on the pale side (a
// positive 99th percentile), though by less of their span than hue: greenness 0.495 against
// 0.460 (0.12 of its 0.3 span), b* by ~2 of its 60. The uniform leaf's dither stays below a
// fifth of that.
TEST(LeafColourAnomaly, ChloroticDirectionPerChannel) {
  const std::pair<ColourChannel, double> expected[] = {{ColourChannel::Greenness, 0.12},
                                                       {ColourChannel::LabB, 0.035}};
  for (const auto& [c, p99] : expected) {
    const auto uniform = features(makeLeaf(0), c);
    const auto dashed = features(makeLeaf(8), c);
    EXPECT_NEAR(dashed[kP99], p99, 0.3 * p99) << phenoarm::core::colourChannelName(c);
    EXPECT_LT(uniform[kP99], 0.2 * p99) << phenoarm::core::colourChannelName(c);
  }
}

TEST(LeafColourAnomaly, BadInputIsAnError) {
  const Leaf leaf = makeLeaf(0);
  const auto hue = computeColourChannel(leaf.rgb, ColourChannel::Hue);
  EXPECT_FALSE(leafColourAnomalyFeatures(hue, leaf.mask, ColourChannel::None).ok());
  EXPECT_FALSE(leafColourAnomalyFeatures({1.0f, 2.0f}, leaf.mask, ColourChannel::Hue).ok());
  const Image8 empty = Image8::zeros(kW, kH, 1);
  auto none = leafColourAnomalyFeatures(hue, empty, ColourChannel::Hue);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("fewer than 16"), std::string::npos);
}
