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

// Raw counts (not symmetric, not normalised) by the definition, one pixel at a time: the
// reference for computeGlcm's joint-histogram counting.
std::vector<double> countByDefinition(const Image8& img, const GlcmParams& p, const Image8* mask) {
  const int L = p.levels;
  std::vector<double> out;
  for (int d : p.distances) {
    for (double a : p.angles_rad) {
      const double dr_raw = std::sin(a) * d, dc_raw = std::cos(a) * d;
      const int dr = static_cast<int>(dr_raw > 0 ? dr_raw + 0.5 : dr_raw - 0.5);
      const int dc = static_cast<int>(dc_raw > 0 ? dc_raw + 0.5 : dc_raw - 0.5);
      std::vector<double> m(static_cast<std::size_t>(L) * L, 0.0);
      for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
          const int ny = y + dr, nx = x + dc;
          if (ny < 0 || ny >= img.height || nx < 0 || nx >= img.width) continue;
          if (mask && (mask->at(x, y) == 0 || mask->at(nx, ny) == 0)) continue;
          m[static_cast<std::size_t>(img.at(x, y)) * L + img.at(nx, ny)] += 1.0;
        }
      }
      out.insert(out.end(), m.begin(), m.end());
    }
  }
  return out;
}

}  // namespace

// The counting pairs offsets into one joint histogram of 8-bit counters (up to 39 levels),
// counts single offsets above that, and keeps 16-bit levels for 256: each path, with and
// without a mask, with an odd number of offsets and offsets pointing up and left.
TEST(Glcm, CountsEqualTheDefinitionOnEveryPath) {
  for (int levels : {2, 5, 32, 39, 40, 255, 256}) {
    const Image8 img = phenoarm::testing::randomLevels(23, 17, levels, 40 + levels);
    Image8 mask = phenoarm::testing::randomLevels(23, 17, 3, 90 + levels);  // 1/3 masked out
    GlcmParams p;
    p.levels = levels;
    p.distances = {1, 4};
    p.angles_rad = {0.0, kPi / 4, kPi / 2, 3 * kPi / 4, -2 * kPi / 3};
    p.symmetric = false;
    p.normalise = false;
    for (const Image8* m : std::vector<const Image8*>{nullptr, &mask}) {
      auto g = computeGlcm(img, p, m);
      ASSERT_TRUE(g.ok()) << g.error().message;
      const auto expected = countByDefinition(img, p, m);
      ASSERT_EQ(g->p.size(), expected.size());
      for (std::size_t k = 0; k < expected.size(); ++k)
        ASSERT_EQ(g->p[k], expected[k]) << "levels " << levels << " mask " << !!m << " entry " << k;
    }
  }
}

// A flat image puts every pair in one cell: far more than the 255 an 8-bit counter holds.
TEST(Glcm, CountsPastTheEightBitCounters) {
  Image8 img = Image8::zeros(300, 200, 1);
  for (auto& v : img.pixels) v = 3;
  img.at(0, 0) = 1;  // one other pair per direction, so the wrapped cell is not the only one
  GlcmParams p;
  p.levels = 8;
  p.symmetric = false;
  p.normalise = false;
  auto g = computeGlcm(img, p);
  ASSERT_TRUE(g.ok());
  const auto expected = countByDefinition(img, p, nullptr);
  for (std::size_t k = 0; k < expected.size(); ++k) ASSERT_EQ(g->p[k], expected[k]) << k;
  EXPECT_EQ(g->at(0, 0, 3, 3), 299.0 * 200 - 1);  // 0 deg: every pair but (0,0)-(1,0)
}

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
