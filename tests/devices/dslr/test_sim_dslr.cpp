// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_dslr.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/leaf_image_segmentation.h"

using namespace phenoarm::devices;

namespace {

// Mean chromaticity "yellowness" r / g over leaf pixels: chlorotic streaks raise it.
double meanRedOverGreen(const phenoarm::core::Image8& rgb, const phenoarm::core::Image8& mask) {
  double s = 0;
  long n = 0;
  for (int y = 0; y < rgb.height; ++y) {
    for (int x = 0; x < rgb.width; ++x) {
      if (!mask.at(x, y)) continue;
      s += (rgb.at(x, y, 0) + 1.0) / (rgb.at(x, y, 1) + 1.0);
      ++n;
    }
  }
  return s / n;
}

}  // namespace

TEST(SimDslr, IntrinsicsFromTheEos6dAndScale) {
  const SimDslrCamera cam;
  const auto k = cam.intrinsics();
  EXPECT_EQ(k.width, 684);   // 5472 / 8
  EXPECT_EQ(k.height, 456);  // 3648 / 8
  // 50 mm over a 36 mm / 684 px pitch = 950 px.
  EXPECT_NEAR(k.fx, 50.0 / (36.0 / 684), 1e-9);
}

TEST(SimDslr, LeafWidthMatchesTheIntrinsics) {
  // The blade is drawn 30-60 mm wide; at 200 mm and fx = 950 px that is 142-285 px across.
  SimLeafAppearance a;
  a.seed = 3;
  const auto img = renderSimLeaf(SimDslrCamera{}, a);
  auto seg = phenoarm::core::segmentLeafImage(img);
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  const double width_px = seg->area_px / (img.width / std::cos(seg->axis_angle_rad));
  EXPECT_GT(width_px, 142 * 0.9);
  EXPECT_LT(width_px, 285 * 1.1);
  EXPECT_LT(std::abs(seg->axis_angle_rad), 16 * M_PI / 180);  // midrib within +-15 deg of x
}

TEST(SimDslr, SameSeedSameImageAndSeverityShows) {
  SimLeafAppearance healthy;
  healthy.seed = 7;
  EXPECT_EQ(renderSimLeaf(SimDslrCamera{}, healthy).pixels,
            renderSimLeaf(SimDslrCamera{}, healthy).pixels);
  SimLeafAppearance mild = healthy, strong = healthy;
  mild.infected = strong.infected = true;
  mild.severity = 0.1;
  strong.severity = 1.0;
  const auto h = renderSimLeaf(SimDslrCamera{}, healthy);
  const auto m = renderSimLeaf(SimDslrCamera{}, mild);
  const auto s = renderSimLeaf(SimDslrCamera{}, strong);
  const auto mask = phenoarm::core::segmentLeafImage(h)->mask;  // same seed: same leaf outline
  const double rh = meanRedOverGreen(h, mask), rm = meanRedOverGreen(m, mask),
               rs = meanRedOverGreen(s, mask);
  EXPECT_LT(rh, rm);
  EXPECT_LT(rm, rs);
}

TEST(SimDslr, SymptomsFromTheBaseStayOnTheBaseSide) {
  SimLeafAppearance a;
  a.seed = 11;
  a.infected = true;
  a.severity = 1.0;
  a.extent = 0.4;
  a.lighting_variation = 0.0;  // so the two halves differ only by the symptoms
  const auto img = renderSimLeaf(SimDslrCamera{}, a);
  const auto mask = phenoarm::core::segmentLeafImage(img)->mask;
  phenoarm::core::Image8 left = mask, right = mask;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) (x < img.width / 2 ? right : left).at(x, y) = 0;
  }
  // The base is towards -x: the left half carries the streaks.
  EXPECT_GT(meanRedOverGreen(img, left), meanRedOverGreen(img, right) + 0.05);
}

TEST(SimDslr, CaptureCarriesMetadataAndVariesPerShot) {
  SimLeafAppearance a;
  a.infected = true;
  a.severity = 0.3;
  SimDslr dslr(SimDslrCamera{}, a);
  auto first = dslr.capture();
  auto second = dslr.capture();
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->metadata.sequence, 0u);
  EXPECT_EQ(second->metadata.sequence, 1u);
  ASSERT_TRUE(first->metadata.truth.has_value());
  EXPECT_TRUE(first->metadata.truth->infected);
  EXPECT_DOUBLE_EQ(first->metadata.truth->severity, 0.3);
  EXPECT_NE(first->rgb.pixels, second->rgb.pixels);  // new shot: new lighting and noise
}
