// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/plant_traits_measure.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/pipeline.h"
#include "core/types.h"
#include "core/workspace_crop.h"
#include "tests/core/sim_cloud_fixture.h"
#include "tests/support/plant_fixtures.h"

namespace phenoarm::core {
namespace {

namespace fx = phenoarm::testing;
using fx::kPiTest;

constexpr double kSoil = 0.14;
constexpr double kStemRadius = 0.005;
constexpr double kTopCollar = 0.24;

struct Seedling {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3d> low_midrib, top_midrib, whorl_midrib;
};

/// The point of the stem's surface at azimuth az and height z.
Eigen::Vector3d stemSurface(double az, double z) {
  return Eigen::Vector3d(0.8 + kStemRadius * std::cos(az), kStemRadius * std::sin(az), z);
}

/// A stem cylinder (10 mm across) to the top collar at 100 mm, a 150 mm leaf at 30 mm, a
/// 200 mm leaf at the top collar on the other side, a 120 mm whorl leaf above it.
Seedling seedling() {
  Seedling s;
  s.points = fx::cylinderFront(0.8, 0.0, kStemRadius, kSoil + 0.01, kTopCollar, 0.003, 0.001);
  fx::append(s.points, fx::ribbonLeaf(stemSurface(0.0, 0.17), 0.0, 0.7, -0.3, 0.15, 0.015, 0.003,
                                      0.001, &s.low_midrib));
  fx::append(s.points, fx::ribbonLeaf(stemSurface(kPiTest, kTopCollar), kPiTest, 0.9, 0.0, 0.20,
                                      0.02, 0.003, 0.001, &s.top_midrib));
  fx::append(s.points, fx::ribbonLeaf(Eigen::Vector3d(0.8, 0.0, kTopCollar + 0.003), 0.5 * kPiTest,
                                      1.5, 1.3, 0.12, 0.006, 0.003, 0.001, &s.whorl_midrib));
  return s;
}

/// The analytic ribbons end square at full width and keep every margin sample: no allowance
/// for an unseen tapering tip or for filtered mixed margin pixels.
TraitsParams analyticTraits() {
  TraitsParams params;
  params.skeleton.tip_allowance_m = 0;
  params.width_edge_allowance_m = 0;
  params.whorl_tip_allowance_m = 0;
  return params;
}

SegmentationParams analyticParams() {
  SegmentationParams params;
  params.trunk.width_bias_m = 0;  // no mixed pixels widen the analytic stem
  return params;
}

TEST(PlantTraitsMeasure, AnalyticSeedling) {
  const Seedling s = seedling();
  MergedCloud cloud;
  cloud.points_base = s.points;
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil, analyticParams());
  const PlantTraits t = measurePlantTraits(cloud, seg, {}, analyticTraits());
  ASSERT_EQ(t.leaf_count, 3);
  ASSERT_TRUE(t.stem_height_m && t.plant_height_m && t.stem_diameter_cylinder_m);
  // Soil to the top collar, 100 mm; the base is found within a few mm (skeleton extension).
  EXPECT_NEAR(*t.stem_height_m, 0.10, 0.006);
  // The whorl's tip is the highest point.
  float top = 0;
  for (const auto& p : s.points) top = std::max(top, p.z());
  EXPECT_NEAR(*t.plant_height_m, top - kSoil, 0.003);
  // Circle fit on the front half of a 10 mm stem with 1 mm noise.
  EXPECT_NEAR(*t.stem_diameter_cylinder_m, 0.010, 0.002);
  EXPECT_FALSE(t.stem_diameter_silhouette_m) << "no views, no silhouette";

  const LeafTraits& low = t.leaves[0];
  const LeafTraits& high = t.leaves[1];
  const LeafTraits& whorl = t.leaves[2];
  EXPECT_TRUE(whorl.whorl);
  ASSERT_TRUE(low.length_m && high.length_m && whorl.length_m);
  EXPECT_NEAR(*low.length_m, 0.15, 0.05 * 0.15);
  // Known limitation, measured: the top collar comes out ~5 mm low (the base extension
  // follows the leaf's steep first direction down into the stem), which lengthens the top
  // leaf by ~10 mm and the whorl (based 2 mm above the collar) by ~7 mm.
  EXPECT_NEAR(*high.length_m, 0.20, 0.07 * 0.20);
  EXPECT_NEAR(*whorl.length_m, 0.121, 0.08 * 0.121);
  // Chord angles of the known midribs.
  const auto chordAngles = [](const std::vector<Eigen::Vector3d>& m) {
    const Eigen::Vector3d c = m.back() - m.front();
    return std::make_pair(std::atan2(c.z(), c.head<2>().norm()), std::atan2(c.y(), c.x()));
  };
  EXPECT_NEAR(*low.inclination_rad, chordAngles(s.low_midrib).first, 0.05);
  EXPECT_NEAR(*low.azimuth_rad, 0.0, 0.08);  // measured 0.056: the chord from a 3 mm-wide base
  EXPECT_NEAR(std::abs(*high.azimuth_rad), kPiTest, 0.05);
  // The centre is the skeleton's midpoint by arc length, close to the true midrib's.
  const Eigen::Vector3d true_centre = pointAtArc(s.low_midrib, 0.5 * polylineLength(s.low_midrib));
  EXPECT_LT((low.center_base - true_centre).norm(), 0.006);
  // The flat ribbon's normal at its centre: tangent x horizontal side, up to sign.
  ASSERT_TRUE(low.center_normal_base);
  const auto pr = projectOntoSkeleton(s.low_midrib, true_centre);
  const Eigen::Vector3d tangent =
      (s.low_midrib[pr.segment + 1] - s.low_midrib[pr.segment]).normalized();
  const Eigen::Vector3d normal = tangent.cross(Eigen::Vector3d::UnitY()).normalized();
  EXPECT_GT(std::abs(low.center_normal_base->dot(normal)), 0.95);
  // Width 15 mm across; one-sided area length x width. Known limitation, measured: 1 mm of
  // range noise on a 15 mm ribbon widens it to ~18.7 mm (the 10-90 % span scaled by 1/0.8
  // spreads the noise too), and the area with it.
  ASSERT_TRUE(low.width_m && low.area_m2);
  EXPECT_NEAR(*low.width_m, 0.015, 0.0045);
  EXPECT_NEAR(*low.area_m2, 0.15 * 0.015, 0.3 * 0.15 * 0.015);
  EXPECT_EQ(low.skeleton_base.front(), low.base_base);
  EXPECT_EQ(low.skeleton_base.back(), low.tip_base);
}

// A narrow blade (6 mm) whose points the range noise spreads along the view rays (3 mm,
// more than the blade's own spread across) is measured across, level and at right angles to
// its midrib, not along the noise: the points' main lateral direction would be the rays.
TEST(PlantTraitsMeasure, NarrowBladeWidthIsNotTheRangeNoise) {
  Seedling s = seedling();
  // The low leaf replaced by a 6 mm one pointing away from a camera that looks down at 40 deg.
  s.points = fx::cylinderFront(0.8, 0.0, kStemRadius, kSoil + 0.01, kTopCollar, 0.003, 0.001);
  auto narrow = fx::ribbonLeaf(stemSurface(0.0, 0.17), 0.0, 0.7, -0.3, 0.15, 0.006, 0.0015);
  const Eigen::Vector3f ray = Eigen::Vector3f(std::cos(0.7f), 0.0f, -std::sin(0.7f));
  std::mt19937 rng(7);
  std::normal_distribution<float> range_noise(0.0f, 0.003f);
  for (auto& p : narrow) p += range_noise(rng) * ray;
  fx::append(s.points, narrow);
  fx::append(s.points, fx::ribbonLeaf(stemSurface(kPiTest, kTopCollar), kPiTest, 0.9, 0.0, 0.20,
                                      0.02, 0.003, 0.001));
  fx::append(s.points, fx::ribbonLeaf(Eigen::Vector3d(0.8, 0.0, kTopCollar + 0.003), 0.5 * kPiTest,
                                      1.5, 1.3, 0.12, 0.006, 0.003, 0.001));
  MergedCloud cloud;
  cloud.points_base = s.points;
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil, analyticParams());
  const PlantTraits t = measurePlantTraits(cloud, seg, {}, analyticTraits());
  ASSERT_EQ(t.leaf_count, 3);
  ASSERT_TRUE(t.leaves[0].width_m);
  EXPECT_NEAR(*t.leaves[0].width_m, 0.006, 0.002);
}

// Points that widen a blade's base (the sheath, the stem, another leaf's base: here an 18 mm
// wide flap over the first 15 mm of a 6 mm blade) do not set its width, the widest slice from
// TraitsParams::width_from_fraction of the length on, nor widen its area.
/// The seedling's stem, top collared leaf and whorl with `low_leaf` as its lower leaf,
/// segmented and measured: that leaf's traits.
LeafTraits lowLeafTraits(const std::vector<Eigen::Vector3f>& low_leaf, const TraitsParams& params) {
  std::vector<Eigen::Vector3f> pts =
      fx::cylinderFront(0.8, 0.0, kStemRadius, kSoil + 0.01, kTopCollar, 0.003, 0.001);
  fx::append(pts, low_leaf);
  fx::append(pts, fx::ribbonLeaf(stemSurface(kPiTest, kTopCollar), kPiTest, 0.9, 0.0, 0.20, 0.02,
                                 0.003, 0.001));
  fx::append(pts, fx::ribbonLeaf(Eigen::Vector3d(0.8, 0.0, kTopCollar + 0.003), 0.5 * kPiTest,
                                 1.5, 1.3, 0.12, 0.006, 0.003, 0.001));
  MergedCloud cloud;
  cloud.points_base = pts;
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil, analyticParams());
  const PlantTraits t = measurePlantTraits(cloud, seg, {}, params);
  EXPECT_EQ(t.leaf_count, 3);
  EXPECT_TRUE(!t.leaves.empty() && t.leaves[0].width_m && t.leaves[0].area_m2);
  return t.leaves.empty() ? LeafTraits{} : t.leaves[0];
}

TEST(PlantTraitsMeasure, WhatWidensTheBladesBaseIsNotItsWidth) {
  const auto measure = [](bool flap, const TraitsParams& params) {
    auto low = fx::ribbonLeaf(stemSurface(0.0, 0.17), 0.0, 0.7, -0.3, 0.15, 0.006, 0.0015);
    if (flap)
      fx::append(low, fx::ribbonLeaf(stemSurface(0.0, 0.17), 0.0, 0.7, 0.6, 0.015, 0.018, 0.0015));
    return lowLeafTraits(low, params);
  };
  TraitsParams every_slice = analyticTraits();
  every_slice.width_from_fraction = 0;
  const LeafTraits with_flap = measure(true, analyticTraits()),
                   blade = measure(false, analyticTraits());
  const LeafTraits base_too = measure(true, every_slice);
  ASSERT_TRUE(with_flap.width_m && blade.width_m && base_too.width_m);
  EXPECT_NEAR(*with_flap.width_m, 0.006, 0.002);  // 7.5 mm: 5 samples across, 10-90 % / 0.8
  EXPECT_EQ(*with_flap.width_m, *blade.width_m);
  EXPECT_NEAR(*with_flap.area_m2 / *blade.area_m2, 1.0, 0.03);
  // The flap, when every slice counts:
  EXPECT_GT(*base_too.width_m, 0.015);
  EXPECT_GT(*base_too.area_m2 / *blade.area_m2, 1.1);
}

// A bottom leaf drooping onto the soil: there soil samples a few millimetres above the
// soil surface (above the segmentation's soil margin) join its tip.
TEST(PlantTraitsMeasure, SoilSamplesAtADroopingTipDoNotWidenTheLeaf) {
  const auto measure = [](const TraitsParams& params) {
    std::vector<Eigen::Vector3f> low;
    float tip_x = 0;
    for (const Eigen::Vector3f& q :
         fx::ribbonLeaf(stemSurface(0.0, 0.17), 0.0, 0.3, -1.2, 0.15, 0.006, 0.0015)) {
      if (q.z() < kSoil + 0.006) continue;  // below the soil, or in its margin
      low.push_back(q);
      if (q.z() < kSoil + 0.012) tip_x = std::max(tip_x, q.x());
    }
    // Soil 6 mm up, 40 mm across, under the last 30 mm of the tip.
    for (double x = tip_x - 0.03; x <= tip_x + 0.005; x += 0.003) {
      for (double y = -0.02; y <= 0.02; y += 0.003) low.emplace_back(x, y, kSoil + 0.006);
    }
    return lowLeafTraits(low, params);
  };
  TraitsParams on_soil = analyticTraits();
  on_soil.width_soil_clearance_m = 0;
  const LeafTraits clear = measure(analyticTraits()), widened = measure(on_soil);
  ASSERT_TRUE(clear.width_m && widened.width_m && clear.length_m && widened.length_m);
  EXPECT_NEAR(*clear.width_m, 0.006, 0.002);
  EXPECT_GT(*widened.width_m, 0.015);
  EXPECT_EQ(*clear.length_m, *widened.length_m) << "the length still counts the low points";
}

// A stretch of blade the cameras did not see (15 mm, more than one 10 mm width slice) still
// counts towards the area, at the width of the blade on either side of it.
TEST(PlantTraitsMeasure, AnUnseenStretchOfBladeKeepsItsArea) {
  const Seedling full = seedling();
  Seedling gap = full;
  gap.points.clear();
  for (const auto& p : full.points) {
    const auto pr = projectOntoSkeleton(full.low_midrib, p.cast<double>());
    const bool hidden = pr.offset.norm() < 0.02 && pr.arc_m > 0.070 && pr.arc_m < 0.085;
    if (!hidden) gap.points.push_back(p);
  }
  ASSERT_LT(gap.points.size(), full.points.size());
  const auto lowLeafArea = [](const Seedling& s) {
    MergedCloud cloud;
    cloud.points_base = s.points;
    const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil, analyticParams());
    const PlantTraits t = measurePlantTraits(cloud, seg, {}, analyticTraits());
    EXPECT_EQ(t.leaf_count, 3);
    return t.leaves.empty() || !t.leaves[0].area_m2 ? 0.0 : *t.leaves[0].area_m2;
  };
  const double with_all = lowLeafArea(full), with_gap = lowLeafArea(gap);
  ASSERT_GT(with_all, 0.0);
  EXPECT_NEAR(with_gap / with_all, 1.0, 0.03) << with_gap << " against " << with_all;
}

TEST(PlantTraitsMeasure, SilhouetteDiameterOfACylinderSeenByOneCamera) {
  // A 12 mm stem 0.8 m in front of a camera with 0.25 deg pixels, rendered ray by ray.
  constexpr double kDiameter = 0.012, kPitch = 0.25 * kPiTest / 180;
  const Eigen::Vector3d origin(0.0, 0.0, 0.20);
  const Eigen::Vector2d centre(0.8, 0.0);
  MergedCloud cloud;
  constexpr int kWidth = 40, kHeight = 60;
  for (int row = 0; row < kHeight; ++row) {
    for (int col = 0; col < kWidth; ++col) {
      const double az = (col - kWidth / 2 + 0.5) * kPitch, el = -(row - kHeight / 2 + 0.5) * kPitch;
      const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      // Ray against the vertical cylinder: |o_xy + t u_xy - c| = r.
      const Eigen::Vector2d w = origin.head<2>() - centre, d = u.head<2>();
      const double a = d.squaredNorm(), b = 2 * w.dot(d),
                   c = w.squaredNorm() - 0.25 * kDiameter * kDiameter;
      const double disc = b * b - 4 * a * c;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      cloud.points_base.push_back((origin + t * u).cast<float>());
      cloud.view_index.push_back(0);
      cloud.pixel_index.push_back(static_cast<std::uint32_t>(row * kWidth + col));
      cloud.confidence.push_back(1.0f);
    }
  }
  StemLeafSegmentation seg;
  seg.soil_height_m = 0.15;
  StemAxis axis;
  axis.point_base = Eigen::Vector3d(centre.x(), centre.y(), 0.15);
  axis.radius_m = 0.5 * kDiameter;
  seg.stem = axis;
  seg.stem_top_z = 0.25;
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i) seg.stem_points.push_back(i);
  seg.labels.assign(cloud.points_base.size(), kLabelStem);
  const PlantTraits t = measurePlantTraits(cloud, seg, {origin});
  ASSERT_TRUE(t.stem_diameter_silhouette_m);
  // Pixel centres that hit the stem: about D / (0.8 m * pitch) = 3.4 per row, so the area
  // over the length is right to within about half a pixel footprint (1.7 mm; measured 1.9).
  EXPECT_NEAR(*t.stem_diameter_silhouette_m, kDiameter, 0.0021);
  EXPECT_EQ(t.stem_diameter_m, t.stem_diameter_silhouette_m) << "the default method";
}

TEST(PlantTraitsMeasure, RolledWhorlHasALevelNormalFacingItsBroadSide) {
  // The seedling with its whorl rolled: above the top collar a strip wound three quarters
  // round a 4 mm tube (-45..225 deg about +x, open towards -y), rising 100 mm. No flat
  // patch: round its centre the points spread 0.55 times as much along y as along x, which
  // the flat-patch bound (0.5) refuses. Its broad side faces +-y.
  Seedling s = seedling();
  std::vector<Eigen::Vector3f> kept;
  for (const auto& p : s.points) {
    if (p.z() <= kTopCollar + 0.002) kept.push_back(p);
  }
  for (int k = 0; k <= 100; ++k) {
    const double z = kTopCollar + 0.003 + 0.001 * k;
    for (int a = 0; a <= 27; ++a) {
      const double theta = kPiTest * (-0.25 + 1.5 * a / 27);
      kept.emplace_back(static_cast<float>(0.8 + 0.004 * std::cos(theta)),
                        static_cast<float>(0.004 * std::sin(theta)), static_cast<float>(z));
    }
  }
  MergedCloud cloud;
  cloud.points_base = kept;
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil, analyticParams());
  const PlantTraits t = measurePlantTraits(cloud, seg, {}, analyticTraits());
  ASSERT_FALSE(t.leaves.empty());
  const LeafTraits& whorl = t.leaves.back();
  ASSERT_TRUE(whorl.whorl);
  ASSERT_TRUE(whorl.center_normal_base) << "a rolled whorl still has a side to image";
  EXPECT_DOUBLE_EQ(whorl.center_normal_base->z(), 0.0);
  EXPECT_GT(std::abs(whorl.center_normal_base->y()), 0.95);
}

TEST(PlantTraitsMeasure, MissingStemGivesNullsWithReasons) {
  const auto pts = fx::ribbonLeaf(Eigen::Vector3d(0.8, 0, 0.2), 0.0, 0.0, 0.0, 0.12, 0.02, 0.003);
  MergedCloud cloud;
  cloud.points_base = pts;
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil);
  const PlantTraits t = measurePlantTraits(cloud, seg, {}, analyticTraits());
  EXPECT_EQ(t.leaf_count, 1);
  EXPECT_FALSE(t.stem_height_m);
  EXPECT_FALSE(t.stem_diameter_m);
  ASSERT_TRUE(t.leaves[0].length_m);
  EXPECT_NEAR(*t.leaves[0].length_m, 0.12, 0.006);
  const bool explained =
      std::any_of(t.warnings.begin(), t.warnings.end(),
                  [](const std::string& w) { return w.find("stem height") != std::string::npos; });
  EXPECT_TRUE(explained);
}

TEST(PlantTraitsMeasure, MismatchedSegmentationMeasuresNothing) {
  MergedCloud cloud;
  cloud.points_base.assign(10, Eigen::Vector3f(0.8f, 0, 0.2f));
  const PlantTraits t = measurePlantTraits(cloud, StemLeafSegmentation{}, {});
  EXPECT_EQ(t.leaf_count, 0);
  EXPECT_FALSE(t.plant_height_m);
  EXPECT_FALSE(t.warnings.empty());
}

TEST(PlantTraitsMeasure, ViewOriginsAreTheCameraCentres) {
  SessionManifest m;
  m.calibration.T_flange_tof.translation() = Eigen::Vector3d(0, 0, 0.1);
  ViewRecord v;
  v.T_base_flange.translation() = Eigen::Vector3d(0.2, 0.3, 0.4);
  v.T_base_flange.linear() =
      Eigen::AngleAxisd(kPiTest, Eigen::Vector3d::UnitX()).toRotationMatrix();
  m.views.push_back(v);
  const auto origins = viewOrigins(m);
  ASSERT_EQ(origins.size(), 1u);
  // The flange's +z points down after the half turn about x, so the camera sits 0.1 below.
  EXPECT_TRUE(origins[0].isApprox(Eigen::Vector3d(0.2, 0.3, 0.3)));
}

TEST(PlantTraitsMeasure, SimulatedV4PlantNearTruth) {
  core::testing::TempDir dir("traits");
  const auto c = core::testing::simulateCase(
      core::testing::simParams(devices::sim::GrowthStage::V4), 6, dir.path());
  NullProgress quiet;
  const auto out = runPipeline(c.session, PipelineParams{}, quiet);
  ASSERT_TRUE(out.ok());
  const PlantTraits& t = out->traits.traits;
  const PlantTruth& truth = c.plant.truth;
  ASSERT_EQ(t.leaf_count, truth.leaf_count);
  // Leaves are numbered bottom to top in both; the benchmark's median error is 5-6 %.
  std::vector<double> errors;
  for (int k = 0; k < truth.leaf_count; ++k) {
    ASSERT_TRUE(t.leaves[k].length_m);
    errors.push_back(std::abs(*t.leaves[k].length_m - truth.leaves[k].length_m) /
                     truth.leaves[k].length_m);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.08);
  EXPECT_TRUE(t.leaves.back().whorl);
  ASSERT_TRUE(t.stem_height_m && t.plant_height_m && t.stem_diameter_m);
  EXPECT_NEAR(*t.stem_height_m, truth.stem_height_m, 0.12 * truth.stem_height_m);
  EXPECT_NEAR(*t.plant_height_m, truth.plant_height_m, 0.05 * truth.plant_height_m);
  // Benchmark: silhouette diameters within 1.8 mm (median), 75th percentile 2.7 mm.
  EXPECT_NEAR(*t.stem_diameter_m, truth.stem_diameter_m, 0.004);
}

TEST(PlantTraitsMeasure, TheSegmentationsWarningsAreReportedOnce) {
  core::testing::TempDir dir("traits_warn");
  const auto c = core::testing::simulateCase(
      core::testing::simParams(devices::sim::GrowthStage::V2), 5, dir.path());
  NullProgress quiet;
  PipelineParams params;
  params.segmentation.design_plant_height_m = 0.05;  // the seedling is "tall": one warning
  const auto out = runPipeline(c.session, params, quiet);
  ASSERT_TRUE(out.ok()) << out.error().message;
  const auto& w = out->traits.traits.warnings;
  const auto shrunk = std::count_if(w.begin(), w.end(), [](const std::string& s) {
    return s.find("segmented shrunk") != std::string::npos;
  });
  EXPECT_EQ(shrunk, 1);
}

}  // namespace
}  // namespace phenoarm::core
