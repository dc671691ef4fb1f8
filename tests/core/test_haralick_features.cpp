// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/haralick_features.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "tests/core/skimage_reference.h"
#include "tests/core/texture_fixtures.h"
#include "tests/support/temp_dir.h"

using phenoarm::core::computeGlcm;
using phenoarm::core::GlcmParams;
using phenoarm::core::haralickFeatures;
using phenoarm::core::Image8;

namespace {

constexpr double kPi = 3.14159265358979323846;

Image8 checkerboard(int n) {
  Image8 img = Image8::zeros(n, n, 1);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) img.at(x, y) = static_cast<std::uint8_t>((x + y) % 2);
  }
  return img;
}

}  // namespace

TEST(HaralickFeatures, CheckerboardHorizontal) {
  // Horizontal neighbours always differ: p(0,1) = p(1,0) = 1/2 and nothing else.
  GlcmParams p;
  p.levels = 2;
  p.angles_rad = {0.0};
  auto g = computeGlcm(checkerboard(8), p);
  ASSERT_TRUE(g.ok());
  const auto f = haralickFeatures(*g, 0, 0);
  EXPECT_NEAR(f.asm_, 0.5, 1e-12);  // 2 * (1/2)^2
  EXPECT_NEAR(f.energy, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(f.contrast, 1.0, 1e-12);           // (i-j)^2 = 1 everywhere
  EXPECT_NEAR(f.homogeneity, 0.5, 1e-12);        // 1/(1+1)
  EXPECT_NEAR(f.correlation, -1.0, 1e-12);       // j = 1 - i exactly
  EXPECT_NEAR(f.entropy, std::log(2.0), 1e-12);  // two equal cells
  EXPECT_NEAR(f.variance, 0.25, 1e-12);          // levels 0/1 with p = 1/2 each
  EXPECT_NEAR(f.sum_average, 1.0, 1e-12);        // i + j = 1 always
  EXPECT_NEAR(f.sum_variance, 0.0, 1e-12);
  EXPECT_NEAR(f.sum_entropy, 0.0, 1e-12);
  EXPECT_NEAR(f.difference_variance, 0.0, 1e-12);  // |i - j| = 1 always
  EXPECT_NEAR(f.difference_entropy, 0.0, 1e-12);
}

TEST(HaralickFeatures, CheckerboardDiagonalIsFlat) {
  // Diagonal neighbours (45 deg) on a checkerboard are always equal: one cell per level. On
  // a 9 x 9 board the 8 x 8 reference pixels hold 32 of each level, so p(0,0) = p(1,1) = 1/2.
  GlcmParams p;
  p.levels = 2;
  p.angles_rad = {kPi / 4};
  auto g = computeGlcm(checkerboard(9), p);
  ASSERT_TRUE(g.ok());
  const auto f = haralickFeatures(*g, 0, 0);
  EXPECT_NEAR(f.contrast, 0.0, 1e-12);
  EXPECT_NEAR(f.homogeneity, 1.0, 1e-12);
  EXPECT_NEAR(f.correlation, 1.0, 1e-12);  // i = j
  EXPECT_NEAR(f.entropy, std::log(2.0), 1e-12);
  EXPECT_NEAR(f.difference_entropy, 0.0, 1e-12);
  // p_{x+y}: k = 0 and k = 2 with 1/2 each -> sum variance 1, sum entropy ln 2.
  EXPECT_NEAR(f.sum_variance, 1.0, 1e-12);
  EXPECT_NEAR(f.sum_entropy, std::log(2.0), 1e-12);
}

TEST(HaralickFeatures, ConstantWindow) {
  Image8 img = Image8::zeros(6, 6, 1);
  for (auto& v : img.pixels) v = 3;
  GlcmParams p;
  p.levels = 8;
  auto g = computeGlcm(img, p);
  ASSERT_TRUE(g.ok());
  const auto f = haralickFeatures(*g, 0, 2);
  EXPECT_NEAR(f.asm_, 1.0, 1e-12);
  EXPECT_NEAR(f.entropy, 0.0, 1e-12);
  EXPECT_NEAR(f.correlation, 1.0, 1e-12);  // sigma = 0: scikit-image's convention
  EXPECT_NEAR(f.sum_average, 6.0, 1e-12);  // i + j = 3 + 3
  EXPECT_NEAR(f.variance, 0.0, 1e-12);
}

TEST(HaralickFeatures, DescriptorAveragesAnglesPerDistance) {
  GlcmParams p;
  p.levels = 2;
  p.distances = {1, 2};
  p.angles_rad = {0.0, kPi / 4};
  auto g = computeGlcm(checkerboard(8), p);
  ASSERT_TRUE(g.ok());
  const auto desc = phenoarm::core::textureDescriptor(*g);
  ASSERT_EQ(desc.names.size(), 2 * phenoarm::core::haralickFeatureNames().size());
  EXPECT_EQ(desc.names[2], "contrast_d1");
  // Distance 1: contrast 1 (0 deg) and 0 (45 deg) -> mean 0.5. Distance 2: both directions
  // land on equal squares -> 0.
  EXPECT_NEAR(desc.values[2], 0.5, 1e-12);
  const std::size_t n = phenoarm::core::haralickFeatureNames().size();
  EXPECT_EQ(desc.names[n + 2], "contrast_d2");
  EXPECT_NEAR(desc.values[n + 2], 0.0, 1e-12);
}

TEST(HaralickFeatures, PerAngleDescriptorKeepsDirections) {
  // Checkerboard, distance 1: contrast 1 at 0 deg, 0 at 45 deg, kept apart per angle.
  GlcmParams p;
  p.levels = 2;
  p.angles_rad = {0.0, kPi / 4};
  auto g = computeGlcm(checkerboard(9), p);
  ASSERT_TRUE(g.ok());
  const auto desc = phenoarm::core::textureDescriptor(*g, true);
  const std::size_t n = phenoarm::core::haralickFeatureNames().size();
  ASSERT_EQ(desc.values.size(), 2 * n);
  EXPECT_EQ(desc.names[2], "contrast_d1_a0");
  EXPECT_EQ(desc.names[n + 2], "contrast_d1_a1");
  EXPECT_NEAR(desc.values[2], 1.0, 1e-12);
  EXPECT_NEAR(desc.values[n + 2], 0.0, 1e-12);
  EXPECT_EQ(desc.names, phenoarm::core::textureDescriptorNames({1}, 2, true));
}

// Every feature scikit-image 0.19's graycoprops has (contrast, dissimilarity, homogeneity,
// energy, correlation, ASM), on random and striped images, several levels, distances and
// angles, to a relative 1e-6 (plus 1e-12 absolute for values that are 0 on both sides).
TEST(HaralickFeatures, MatchScikitImageGraycoprops) {
  if (!phenoarm::testing::skimageAvailable()) {
    GTEST_SKIP() << "python3-skimage not installed (apt-get install python3-skimage); "
                    "scikit-image comparison skipped";
  }
  phenoarm::testing::TempDir dir("haralick_skimage");
  struct Case {
    Image8 img;
    GlcmParams params;
  };
  std::vector<Case> cases;
  for (int levels : {8, 32, 64}) {
    GlcmParams p;
    p.levels = levels;
    p.distances = {1, 2, 4};
    p.angles_rad = {0.0, kPi / 4, kPi / 2, 3 * kPi / 4};
    cases.push_back({phenoarm::testing::randomLevels(48, 40, levels, 100 + levels), p});
    cases.push_back({phenoarm::testing::stripedLevels(64, 64, levels, 200 + levels), p});
  }
  for (const auto& c : cases) {
    std::string error;
    auto ref = phenoarm::testing::runSkimageReference(dir.path(), c.img, c.params, error);
    ASSERT_TRUE(ref.has_value()) << error;
    auto g = computeGlcm(c.img, c.params);
    ASSERT_TRUE(g.ok());
    const auto& props = (*ref)["props"];
    for (std::size_t d = 0; d < c.params.distances.size(); ++d) {
      for (std::size_t a = 0; a < c.params.angles_rad.size(); ++a) {
        const auto f = haralickFeatures(*g, d, a);
        const std::map<std::string, double> ours{
            {"contrast", f.contrast},       {"dissimilarity", f.dissimilarity},
            {"homogeneity", f.homogeneity}, {"energy", f.energy},
            {"correlation", f.correlation}, {"ASM", f.asm_}};
        for (const auto& [name, value] : ours) {
          const double e = props[name][d][a].get<double>();
          EXPECT_NEAR(value, e, 1e-6 * std::abs(e) + 1e-12)
              << name << " levels " << c.params.levels << " d " << c.params.distances[d] << " a "
              << c.params.angles_rad[a];
        }
      }
    }
  }
}
