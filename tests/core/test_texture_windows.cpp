// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/texture_windows.h"

#include <cmath>

#include <gtest/gtest.h>

using phenoarm::core::extractTextureWindows;
using phenoarm::core::Image8;
using phenoarm::core::LeafImageSegmentation;
using phenoarm::core::TextureWindowParams;
using phenoarm::core::WindowLayout;

namespace {

// A horizontal leaf band (rows 40..119) with grey = x (a ramp along the leaf), so a window's
// mean grey tells where along the leaf it was cut.
struct Fixture {
  Image8 rgb = Image8::zeros(240, 160, 3);
  LeafImageSegmentation seg;
  Fixture() {
    seg.mask = Image8::zeros(240, 160, 1);
    for (int y = 0; y < 160; ++y) {
      for (int x = 0; x < 240; ++x) {
        for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = static_cast<std::uint8_t>(x);
        if (y >= 40 && y < 120) seg.mask.at(x, y) = 255;
      }
    }
    seg.centroid_x = 119.5;
    seg.centroid_y = 79.5;
    seg.axis_angle_rad = 0.0;
  }
};

double meanGrey(const Image8& g) {
  double s = 0;
  for (auto v : g.pixels) s += v;
  return s / g.pixels.size();
}

}  // namespace

TEST(TextureWindows, CentreWindowSitsAtTheImageCentre) {
  Fixture f;
  TextureWindowParams p;
  p.layout = WindowLayout::Centre;
  p.side_px = 40;
  auto w = extractTextureWindows(f.rgb, f.seg, p);
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_EQ(w->size(), 1u);
  EXPECT_NEAR((*w)[0].leaf_fraction, 1.0, 1e-9);    // 40 px inside an 80 px band
  EXPECT_NEAR(meanGrey((*w)[0].grey), 119.5, 1.0);  // the ramp's value at the centre column
}

TEST(TextureWindows, AlongLeafSpansTheVisibleLength) {
  Fixture f;
  TextureWindowParams p;
  p.layout = WindowLayout::AlongLeaf;
  p.side_px = 40;
  p.count = 5;
  auto w = extractTextureWindows(f.rgb, f.seg, p);
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_EQ(w->size(), 5u);
  // Leaf spans x = 0..239: first centre 20 px in from one end, last 20 px from the other,
  // evenly spaced: 19.5 + k * 50 (the ramp, sampled bilinearly, reads the same numbers).
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(meanGrey((*w)[k].grey), 20.0 + 50.0 * k, 1.5) << k;
  for (const auto& win : *w) EXPECT_NEAR(win.centre_y, 79.5, 0.5);  // re-centred across the band
}

TEST(TextureWindows, TooNarrowLeafIsAClearError) {
  Fixture f;
  TextureWindowParams p;
  p.side_px = 120;  // wider than the 80 px band: at most 67 % leaf
  auto w = extractTextureWindows(f.rgb, f.seg, p);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("smaller windows"), std::string::npos);
}
