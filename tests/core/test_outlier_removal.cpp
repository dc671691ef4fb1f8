// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/outlier_removal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "core/workspace_crop.h"
#include "sim_cloud_fixture.h"

namespace phenoarm::core {
namespace {

/// Uniform in [-0.5, 0.5) from mt19937, whose sequence the standard fixes (the standard
/// distributions are not portable).
double centred(std::mt19937& rng) {
  return static_cast<double>(rng()) / 4294967296.0 - 0.5;
}

/// An organised view of a plane 1 m in front of the camera, `w` x `h` pixels at 3 mm.
Cloud planeView(int w, int h) {
  Cloud c;
  c.width = static_cast<std::uint32_t>(w);
  c.height = static_cast<std::uint32_t>(h);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      TofPoint p;
      p.x = 0.003f * static_cast<float>(col - w / 2);
      p.y = 0.003f * static_cast<float>(row - h / 2);
      p.z = 1.0f;
      p.amplitude = 1000.0f;
      p.confidence = 1.0f;
      c.points.push_back(p);
    }
  }
  return c;
}

TEST(FlyingPixels, LowConfidencePixelsGo) {
  Cloud c = planeView(10, 10);
  c.at(4, 4).confidence = 0.01f;  // below the default 0.05
  c.at(6, 6).confidence = 0.06f;  // above it
  const FlyingPixelResult r = removeFlyingPixels(c);
  EXPECT_EQ(r.valid_in, 100u);
  EXPECT_EQ(r.low_confidence, 1u);
  EXPECT_EQ(r.unsupported, 0u);
  EXPECT_FALSE(r.keep[4 * 10 + 4]);
  EXPECT_TRUE(r.keep[6 * 10 + 6]);
  EXPECT_FALSE(r.cloud.at(4, 4).valid());
  EXPECT_TRUE(r.cloud.at(6, 6).valid());
  EXPECT_EQ(r.cloud.width, 10u);
  EXPECT_EQ(r.cloud.height, 10u);
}

TEST(FlyingPixels, PixelsBetweenTwoSurfacesGoTheSurfacesStay) {
  // Left half at 1.0 m, right half at 1.5 m, and the column between them mixed: each pixel
  // reads between the two, by how much of it sees which side, which changes from row to
  // row along a real edge (here alternating 30 % / 70 %). Every mixed pixel is then more than
  // 0.1 m from any neighbour, far beyond 0.02 * range.
  Cloud c = planeView(20, 10);
  for (int row = 0; row < 10; ++row) {
    for (int col = 0; col < 20; ++col) {
      TofPoint& p = c.at(static_cast<std::uint32_t>(col), static_cast<std::uint32_t>(row));
      const float mixed = row % 2 == 0 ? 1.15f : 1.35f;
      const float z = col < 10 ? 1.0f : col == 10 ? mixed : 1.5f;
      p.x *= z;
      p.y *= z;
      p.z = z;
    }
  }
  const FlyingPixelResult r = removeFlyingPixels(c);
  EXPECT_EQ(r.unsupported, 10u);
  for (int row = 0; row < 10; ++row) {
    for (int col = 0; col < 20; ++col)
      EXPECT_EQ(r.keep[static_cast<std::size_t>(row * 20 + col)], col != 10) << col;
  }
}

TEST(FlyingPixels, IsolatedPixelGoesOnePixelWideTipStays) {
  Cloud c = planeView(12, 12);
  for (TofPoint& p : c.points) p = TofPoint{};  // all invalid
  // A one-pixel-wide line (a thin leaf tip seen edge-on) and a lone pixel far from it.
  for (int col = 0; col < 8; ++col) {
    TofPoint& p = c.at(static_cast<std::uint32_t>(col), 3);
    p.x = 0.003f * static_cast<float>(col);
    p.y = 0.0f;
    p.z = 0.8f;
    p.confidence = 1.0f;
    p.amplitude = 1000.0f;
  }
  TofPoint& lone = c.at(10, 10);
  lone.x = lone.y = 0.0f;
  lone.z = 0.8f;
  lone.confidence = 1.0f;
  const FlyingPixelResult r = removeFlyingPixels(c);
  EXPECT_EQ(r.valid_in, 9u);
  EXPECT_EQ(r.unsupported, 1u);
  EXPECT_FALSE(r.keep[10 * 12 + 10]);
  for (int col = 0; col < 8; ++col) EXPECT_TRUE(r.keep[static_cast<std::size_t>(3 * 12 + col)]);
}

TEST(FlyingPixels, UnorganisedCloudGetsTheConfidenceTestOnlyWithWarning) {
  Cloud c = planeView(10, 10);
  c.width = 100;
  c.height = 1;
  c.points[5].confidence = 0.0f;
  c.points[7].z = 3.0f;  // a depth jump the neighbour test would catch
  const FlyingPixelResult r = removeFlyingPixels(c);
  EXPECT_EQ(r.low_confidence, 1u);
  EXPECT_EQ(r.unsupported, 0u);
  EXPECT_TRUE(r.keep[7]);
  ASSERT_EQ(r.warnings.size(), 1u);
}

TEST(FlyingPixels, EmptyAndAllNanViewsGiveEmptyResults) {
  EXPECT_TRUE(removeFlyingPixels(Cloud{}).keep.empty());
  Cloud nan_view = planeView(8, 8);
  for (TofPoint& p : nan_view.points) p = TofPoint{};
  const FlyingPixelResult r = removeFlyingPixels(nan_view);
  EXPECT_EQ(r.valid_in, 0u);
  EXPECT_EQ(std::count(r.keep.begin(), r.keep.end(), 1), 0);
  EXPECT_TRUE(r.warnings.empty());
}

/// A 60 x 60 grid plane (3 mm pitch, 0.5 mm noise) and `outliers` points 2 to 10 cm off it.
MergedCloud planeWithOutliers(int outliers, std::size_t& inliers) {
  std::mt19937 rng(42);
  MergedCloud c;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      c.points_base.emplace_back(0.003f * i, 0.003f * j, static_cast<float>(0.001 * centred(rng)));
    }
  }
  inliers = c.points_base.size();
  for (int k = 0; k < outliers; ++k) {
    const double side = centred(rng) < 0 ? -1.0 : 1.0;
    const double height = side * (0.02 + 0.08 * (centred(rng) + 0.5));
    c.points_base.emplace_back(static_cast<float>(0.18 * (centred(rng) + 0.5)),
                               static_cast<float>(0.18 * (centred(rng) + 0.5)),
                               static_cast<float>(height));
  }
  c.view_index.assign(c.points_base.size(), 0);
  return c;
}

TEST(StatisticalOutliers, PlaneWithInjectedOutliers) {
  std::size_t inliers = 0;
  const MergedCloud c = planeWithOutliers(72, inliers);  // 2 % outliers
  const OutlierResult r = removeStatisticalOutliers(c);
  std::size_t outliers_kept = 0, inliers_removed = 0;
  for (std::size_t i = 0; i < c.points_base.size(); ++i) {
    if (i < inliers && !r.keep[i]) ++inliers_removed;
    if (i >= inliers && r.keep[i]) ++outliers_kept;
  }
  std::printf("[sor] plane: threshold %.2f mm (mean %.2f mm), inliers removed %zu of %zu\n",
              r.threshold_m * 1e3, r.mean_distance_m * 1e3, inliers_removed, inliers);
  // An outlier's 10 nearest neighbours are other outliers centimetres away; an inlier's are
  // grid neighbours 3-9 mm away. The outliers' spread lifts the cut above even the plane's
  // corner points (whose neighbours lie on one side only).
  EXPECT_EQ(outliers_kept, 0u);
  EXPECT_LT(inliers_removed, inliers / 100);
  EXPECT_EQ(r.removed, 72u + inliers_removed);
  EXPECT_EQ(r.cloud.points_base.size(), c.points_base.size() - r.removed);
}

TEST(StatisticalOutliers, NonFinitePointsGoSmallCloudsStayWithWarning) {
  MergedCloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points_base = {{0, 0, 0}, {nan, 0, 0}, {0.01f, 0, 0}};
  const OutlierResult r = removeStatisticalOutliers(c);
  EXPECT_EQ(r.keep, (std::vector<std::uint8_t>{1, 0, 1}));
  ASSERT_EQ(r.warnings.size(), 1u);  // 2 finite points cannot have 10 neighbours
  EXPECT_TRUE(removeStatisticalOutliers(MergedCloud{}).cloud.points_base.empty());
}

TEST(RadiusOutliers, IsolatedPointsGoThePlaneStays) {
  std::size_t inliers = 0;
  const MergedCloud c = planeWithOutliers(72, inliers);
  const OutlierResult r = removeRadiusOutliers(c, {0.01, 3});
  std::size_t outliers_kept = 0, inliers_removed = 0;
  for (std::size_t i = 0; i < c.points_base.size(); ++i) {
    if (i < inliers && !r.keep[i]) ++inliers_removed;
    if (i >= inliers && r.keep[i]) ++outliers_kept;
  }
  // Within 1 cm a plane point has >= 3 grid neighbours (even a corner has 8+); 72 outliers
  // spread over 18 x 18 x 20 cm are ~4 cm apart, so at most a rare pair could meet.
  EXPECT_EQ(inliers_removed, 0u);
  EXPECT_LE(outliers_kept, 1u);
  EXPECT_EQ(removeRadiusOutliers(c, {0.0, 3}).removed, 0u);
}

TEST(OutlierFilters, SimulatedPlantsTruth) {
  // 8 simulated plants, V2..V5 twice: the flying-pixel filter per view, then merge, crop and
  // statistical outlier removal, tallied against the per-point truth of sim_cloud_fixture.h.
  testing::TempDir dir("outliers");
  testing::TruthCounts raw, flying, sor_in, sor_out;
  for (int k = 0; k < 8; ++k) {
    const testing::SimCase c =
        testing::simulateCase(testing::simParams(static_cast<devices::sim::GrowthStage>(2 + k % 4)),
                              5000 + k, dir.path());
    const Workspace& ws = c.session.manifest.workspace;
    const auto add = [](testing::TruthCounts& to, const testing::TruthCounts& n) {
      to.background += n.background;
      to.plant_surface += n.plant_surface;
      to.plant_mixed += n.plant_mixed;
    };
    add(raw, testing::countTruth(testing::classifyPoints(
                 cropToWorkspace(mergeViews(c.session, {}), ws).in_box, c)));
    const LoadedSession filtered =
        testing::filterViews(c.session, [](const Cloud& v) { return removeFlyingPixels(v).cloud; });
    const CropResult crop = cropToWorkspace(mergeViews(filtered, {}), ws);
    add(flying, testing::countTruth(testing::classifyPoints(crop.in_box, c)));
    add(sor_in, testing::countTruth(testing::classifyPoints(crop.plant, c)));
    add(sor_out, testing::countTruth(
                     testing::classifyPoints(removeStatisticalOutliers(crop.plant).cloud, c)));
  }
  std::printf(
      "[flying] in the box: mixed plant pixels %zu -> %zu (%.1f %% removed), plant surface %zu -> "
      "%zu "
      "(%.1f %% lost)\n",
      raw.plant_mixed, flying.plant_mixed, 100.0 - 100.0 * flying.plant_mixed / raw.plant_mixed,
      raw.plant_surface, flying.plant_surface,
      100.0 - 100.0 * flying.plant_surface / raw.plant_surface);
  std::printf(
      "[sor] after the crop: background %zu -> %zu, mixed %zu -> %zu, plant surface %zu -> %zu "
      "(%.1f %% lost)\n",
      sor_in.background, sor_out.background, sor_in.plant_mixed, sor_out.plant_mixed,
      sor_in.plant_surface, sor_out.plant_surface,
      100.0 - 100.0 * sor_out.plant_surface / sor_in.plant_surface);
  // Measured on these seeds: ~94 % of the mixed pixels go and ~4 % of the surface pixels
  // (true leaf-edge pixels whose confidence is low too). Bounds with some room:
  EXPECT_LT(flying.plant_mixed, raw.plant_mixed / 12);
  EXPECT_GT(flying.plant_surface, 90 * raw.plant_surface / 100);
  // The thesis's k = 10, beta = 1 cuts everything a sigma above the mean spacing: it takes
  // most of the remaining stray points, and ~5 % of good ones with them.
  EXPECT_LT(sor_out.background + sor_out.plant_mixed, (sor_in.background + sor_in.plant_mixed) / 2);
  EXPECT_GT(sor_out.plant_surface, 90 * sor_in.plant_surface / 100);
}

}  // namespace
}  // namespace phenoarm::core
