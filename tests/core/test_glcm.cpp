// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/glcm.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/skimage_reference.h"
#include "tests/core/texture_fixtures.h"
#include "tests/support/temp_dir.h"

using phenoarm::core::computeGlcm;
using phenoarm::core::GlcmParams;
using phenoarm::core::Image8;
using phenoarm::core::quantiseGrey;

namespace {

constexpr double kPi = 3.14159265358979323846;

Image8 fromRows(const std::vector<std::vector<int>>& rows) {
  Image8 img = Image8::zeros(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), 1);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) img.at(x, y) = static_cast<std::uint8_t>(rows[y][x]);
  }
  return img;
}

// The 4 x 4 example of scikit-image's graycomatrix docstring.
Image8 docstringImage() {
  return fromRows({{0, 0, 1, 1}, {0, 0, 1, 1}, {0, 2, 2, 2}, {2, 2, 3, 3}});
}

}  // namespace

TEST(Glcm, DocstringCountsWithoutSymmetry) {
  GlcmParams p;
  p.levels = 4;
  p.distances = {1};
  p.angles_rad = {0.0, kPi / 2};
  p.symmetric = false;
  p.normalise = false;
  auto g = computeGlcm(docstringImage(), p);
  ASSERT_TRUE(g.ok()) << g.error().message;
  // Angle 0, counted by hand (and printed in the docstring): row 0 is [2 2 1 0].
  const int expect0[4][4] = {{2, 2, 1, 0}, {0, 2, 0, 0}, {0, 0, 3, 1}, {0, 0, 0, 1}};
  // Angle pi/2 (one row down): [[3 0 2 0], [0 2 2 0], [0 0 1 2], [0 0 0 0]] in the docstring.
  const int expect90[4][4] = {{3, 0, 2, 0}, {0, 2, 2, 0}, {0, 0, 1, 2}, {0, 0, 0, 0}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(g->at(0, 0, i, j), expect0[i][j]) << i << "," << j;
      EXPECT_EQ(g->at(0, 1, i, j), expect90[i][j]) << i << "," << j;
    }
  }
  // 4 rows x 3 horizontal pairs; 3 rows x 4 vertical pairs.
  EXPECT_EQ(g->pairs[0], 12u);
  EXPECT_EQ(g->pairs[1], 12u);
}

TEST(Glcm, SymmetricNormalisedSumsToOneAndIsSymmetric) {
  GlcmParams p;
  p.levels = 8;
  p.distances = {1, 3};
  auto g = computeGlcm(phenoarm::testing::randomLevels(40, 30, 8, 7), p);
  ASSERT_TRUE(g.ok());
  for (std::size_t d = 0; d < 2; ++d) {
    for (std::size_t a = 0; a < 4; ++a) {
      double sum = 0;
      for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
          sum += g->at(d, a, i, j);
          EXPECT_DOUBLE_EQ(g->at(d, a, i, j), g->at(d, a, j, i));
        }
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
}

TEST(Glcm, MaskCountsOnlyPairsInsideIt) {
  // Masking out the right half must give exactly the matrices of the left half on its own.
  const Image8 img = phenoarm::testing::randomLevels(20, 10, 4, 3);
  Image8 mask = Image8::zeros(20, 10, 1);
  Image8 left = Image8::zeros(10, 10, 1);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      mask.at(x, y) = 255;
      left.at(x, y) = img.at(x, y);
    }
  }
  GlcmParams p;
  p.levels = 4;
  auto masked = computeGlcm(img, p, &mask);
  auto cropped = computeGlcm(left, p);
  ASSERT_TRUE(masked.ok() && cropped.ok());
  EXPECT_EQ(masked->pairs, cropped->pairs);
  for (std::size_t k = 0; k < masked->p.size(); ++k) EXPECT_DOUBLE_EQ(masked->p[k], cropped->p[k]);
}

TEST(Glcm, QuantisesUniformly) {
  Image8 grey = Image8::zeros(4, 1, 1);
  grey.pixels = {0, 7, 8, 255};
  auto q = quantiseGrey(grey, 32);
  ASSERT_TRUE(q.ok());
  // 256 / 32 = 8 grey values per level: 7 -> 0, 8 -> 1, 255 -> 31.
  EXPECT_EQ(q->pixels, (std::vector<std::uint8_t>{0, 0, 1, 31}));
  EXPECT_FALSE(quantiseGrey(grey, 1).ok());
}

TEST(Glcm, RejectsBadInputWithAMessage) {
  GlcmParams p;
  p.levels = 4;
  Image8 img = docstringImage();
  img.at(0, 0) = 4;  // not below levels
  auto r = computeGlcm(img, p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("quantise"), std::string::npos);
  p.distances = {0};
  EXPECT_FALSE(computeGlcm(docstringImage(), p).ok());
  p.distances = {1};
  Image8 small_mask = Image8::zeros(2, 2, 1);
  EXPECT_FALSE(computeGlcm(docstringImage(), p, &small_mask).ok());
  EXPECT_FALSE(computeGlcm(Image8{}, p).ok());
}

// Every matrix entry against scikit-image's graycomatrix(symmetric=True, normed=True),
// including distances > 1 and an angle off the four main directions (30 deg).
TEST(Glcm, MatchesScikitImage) {
  if (!phenoarm::testing::skimageAvailable()) {
    GTEST_SKIP() << "python3-skimage not installed (apt-get install python3-skimage); "
                    "scikit-image comparison skipped";
  }
  phenoarm::testing::TempDir dir("glcm_skimage");
  GlcmParams p;
  p.levels = 16;
  p.distances = {1, 2, 5};
  p.angles_rad = {0.0, kPi / 6, kPi / 4, kPi / 2, 3 * kPi / 4};
  for (const Image8& img : {phenoarm::testing::randomLevels(37, 29, 16, 11),
                            phenoarm::testing::stripedLevels(50, 41, 16, 12)}) {
    std::string error;
    auto ref = phenoarm::testing::runSkimageReference(dir.path(), img, p, error);
    ASSERT_TRUE(ref.has_value()) << error;
    auto g = computeGlcm(img, p);
    ASSERT_TRUE(g.ok());
    const auto& expected = (*ref)["glcm"];
    ASSERT_EQ(expected.size(), g->p.size());
    for (std::size_t k = 0; k < g->p.size(); ++k) {
      const double e = expected[k].get<double>();
      // Both divide the same integer counts by the same sum: equal to rounding.
      EXPECT_NEAR(g->p[k], e, 1e-6 * std::abs(e) + 1e-15) << "entry " << k;
    }
  }
}
