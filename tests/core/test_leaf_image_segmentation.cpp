// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_image_segmentation.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

using phenoarm::core::Image8;
using phenoarm::core::LeafSegmentationMethod;
using phenoarm::core::segmentLeafImage;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A dark background with a green 160 px long band of half-width `hw` px at the centre at
// `angle` (wholly inside the image, so its principal axis is exactly `angle`), a pale
// "chlorotic" patch and a grey hole inside it, and a small green speck far from it.
Image8 bandImage(int w, int h, double angle, double hw) {
  Image8 img = Image8::zeros(w, h, 3);
  const double c = std::cos(angle), s = std::sin(angle);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = x - (w - 1) / 2.0, dy = y - (h - 1) / 2.0;
      const double across = -dx * s + dy * c, along = dx * c + dy * s;
      std::uint8_t rgb[3] = {40, 38, 36};
      if (std::abs(across) < hw && std::abs(along) < 80) {
        rgb[0] = 70;
        rgb[1] = 150;
        rgb[2] = 40;
        // Pale patch: ExG = (2*170 - 160 - 60) / 390 = 0.31, still leaf.
        if (std::abs(along) < 10 && std::abs(across) < 5) {
          rgb[0] = 160;
          rgb[1] = 170;
          rgb[2] = 60;
        }
        // A grey hole (ExG ~ 0) inside the leaf, closed by hole filling.
        if (std::abs(along - 40) < 6 && std::abs(across) < 6) {
          rgb[0] = 90;
          rgb[1] = 90;
          rgb[2] = 90;
        }
      }
      if (x < 4 && y < 4) {
        rgb[0] = 70;
        rgb[1] = 150;
        rgb[2] = 40;
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = rgb[k];
    }
  }
  return img;
}

}  // namespace

TEST(LeafImageSegmentation, FindsBandItsAxisAndFillsHoles) {
  const double angle = 20 * kPi / 180;
  const Image8 img = bandImage(260, 200, angle, 25);
  auto seg = segmentLeafImage(img);
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  EXPECT_NEAR(seg->axis_angle_rad, angle, 0.02);  // the band is far longer than wide
  EXPECT_NEAR(seg->centroid_x, 129.5, 1.0);
  EXPECT_NEAR(seg->centroid_y, 99.5, 1.0);
  // The grey hole at along = 40 is leaf after filling; the 4 x 4 speck is not (not the largest).
  const int hx = static_cast<int>(129.5 + 40 * std::cos(angle)),
            hy = static_cast<int>(99.5 + 40 * std::sin(angle));
  EXPECT_EQ(seg->mask.at(hx, hy), 255);
  EXPECT_EQ(seg->mask.at(1, 1), 0);
  EXPECT_EQ(seg->mask.at(100, 5), 0);  // background above the band
  EXPECT_GT(seg->elongation, 2.0);
}

TEST(LeafImageSegmentation, HsvMethodAgreesOnAPlainBand) {
  auto seg = segmentLeafImage(bandImage(200, 150, 0.0, 25), {LeafSegmentationMethod::HsvThreshold});
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  // 160 columns x 50 rows (|across| < 25 about row 74.5), the grey hole filled.
  EXPECT_NEAR(static_cast<double>(seg->area_px), 160.0 * 50, 160.0 * 2);
}

TEST(LeafImageSegmentation, NoLeafIsAClearError) {
  Image8 img = Image8::zeros(100, 80, 3);
  for (auto& v : img.pixels) v = 60;
  auto seg = segmentLeafImage(img);
  ASSERT_FALSE(seg.ok());
  EXPECT_NE(seg.error().message.find("No leaf in view"), std::string::npos);
  EXPECT_FALSE(segmentLeafImage(Image8::zeros(10, 10, 1)).ok());
}

namespace {

// A dark 300 x 200 background with green axis-aligned rectangles [x0, x1) x [y0, y1).
struct Box {
  int x0, y0, x1, y1;
  long area() const { return static_cast<long>(x1 - x0) * (y1 - y0); }
};
Image8 boxesImage(const std::vector<Box>& boxes) {
  Image8 img = Image8::zeros(300, 200, 3);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      std::uint8_t rgb[3] = {40, 38, 36};
      for (const Box& b : boxes) {
        if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1) {
          rgb[0] = 70;
          rgb[1] = 150;
          rgb[2] = 40;
        }
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = rgb[k];
    }
  }
  return img;
}

}  // namespace

// The camera is aimed at the target leaf's centre: a leaf over the image centre is kept even
// when an (out-of-focus, nearer) leaf off-centre is bigger. The largest-component rule, which
// prefer_centre = false keeps, takes the big one.
TEST(LeafImageSegmentation, PrefersTheLeafOverTheImageCentre) {
  const Box centre{110, 80, 190, 120};  // 80 x 40 = 3200 px, holds pixel (149.5, 99.5)
  const Box big{0, 0, 100, 70};         // 7000 px, off-centre
  const Image8 img = boxesImage({centre, big});
  auto seg = segmentLeafImage(img);
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  // Rectangles survive the opening and closing but for their corner pixels (the 3 px
  // elliptical opening kernel is a cross): at most 4 px lost, far from the other box's area.
  EXPECT_NEAR(static_cast<double>(seg->area_px), centre.area(), 4);
  EXPECT_NEAR(seg->centroid_x, 149.5, 0.5);
  EXPECT_NEAR(seg->centroid_y, 99.5, 0.5);
  EXPECT_EQ(seg->mask.at(10, 10), 0);

  phenoarm::core::LeafSegmentationParams largest;
  largest.prefer_centre = false;
  auto old = segmentLeafImage(img, largest);
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_NEAR(static_cast<double>(old->area_px), big.area(), 4);
}

// No leaf over the centre: the nearest big-enough one; one below min_area_fraction (2 % of
// 60000 = 1200 px) does not count even at the centre.
TEST(LeafImageSegmentation, TakesTheNearestBigEnoughLeafWhenNoneIsAtTheCentre) {
  const Box speck{140, 90, 160, 110};  // 400 px over the centre: too small
  const Box near{200, 60, 260, 140};   // 4800 px, 50 px right of the centre
  const Box far{0, 0, 110, 60};        // 6600 px, farther (corner (110, 60) is 56 px off)
  auto seg = segmentLeafImage(boxesImage({speck, near, far}));
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  EXPECT_NEAR(static_cast<double>(seg->area_px), near.area(), 4);
  EXPECT_NEAR(seg->centroid_x, 229.5, 0.5);
}
