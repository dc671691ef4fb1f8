// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/stem_leaf_segmentation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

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
constexpr double kLowerCollar = 0.17;
constexpr double kTopCollar = 0.24;  // stem height 100 mm

/// A V2 seedling made of analytic parts: a stem cylinder up to the top collar, a collared
/// leaf at each collar on opposite sides, and the whorl leaf leaving the axis just above the
/// top collar at `whorl_elevation`, drooping by 0.2 rad to its tip (1.5707 stays in the
/// stem's column; 1.5 leans out of it near the tip, as a real whorl does).
/// The seedling's stem and its two collared leaves, without the whorl.
std::vector<Eigen::Vector3f> collaredSeedling() {
  auto pts = fx::cylinderFront(0.8, 0.0, kStemRadius, kSoil + 0.01, kTopCollar, 0.003, 0.001);
  const auto surface = [](double az, double z) {
    return Eigen::Vector3d(0.8 + kStemRadius * std::cos(az), kStemRadius * std::sin(az), z);
  };
  fx::append(pts, fx::ribbonLeaf(surface(0.0, kLowerCollar), 0.0, 0.7, -0.3, 0.15, 0.015, 0.003, 0.001));
  fx::append(pts, fx::ribbonLeaf(surface(kPiTest, kTopCollar), kPiTest, 0.9, 0.0, 0.20, 0.02, 0.003, 0.001));
  return pts;
}

std::vector<Eigen::Vector3f> analyticSeedling(double whorl_elevation) {
  auto pts = collaredSeedling();
  fx::append(pts, fx::ribbonLeaf(Eigen::Vector3d(0.8, 0.0, kTopCollar + 0.003), 0.5 * kPiTest, whorl_elevation,
                                           whorl_elevation - 0.2, 0.12, 0.006, 0.003, 0.001));
  return pts;
}

/// The analytic parts have no mixed pixels widening the stem's silhouette.
SegmentationParams analyticParams() {
  SegmentationParams params;
  params.trunk.width_bias_m = 0;
  return params;
}

TEST(StemLeafSegmentation, RobustFindsCollaredLeavesAndTheWhorl) {
  const auto pts = analyticSeedling(1.5);
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_TRUE(seg.stem.has_value());
  ASSERT_EQ(seg.leaves.size(), 3u);
  EXPECT_FALSE(seg.leaves[0].whorl);
  EXPECT_FALSE(seg.leaves[1].whorl);
  EXPECT_TRUE(seg.leaves[2].whorl) << "the upright top leaf is the whorl";
  // The top collar comes from the top leaf's skeleton extended to the stem surface: within
  // a few millimetres of where the blade leaves the stem.
  ASSERT_TRUE(seg.stem_top_z.has_value());
  EXPECT_NEAR(*seg.stem_top_z, kTopCollar, 0.006);
  EXPECT_NEAR(seg.leaves[0].base_base.z(), kLowerCollar, 0.006);
  EXPECT_NEAR(seg.stem->radius_m, kStemRadius, 0.002);
  // The axis runs through the stem (a few degrees of tilt from the leaf bases beside it do
  // not matter for the collars): within 2 mm of the stem's centre at mid-height.
  const Eigen::Vector3d mid = seg.stem->pointAtHeight(0.5 * (kSoil + kTopCollar));
  EXPECT_LT(std::hypot(mid.x() - 0.8, mid.y()), 0.002);
  // Every stem sample away from the collars is labelled stem.
  std::size_t stem = 0, stem_ok = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = std::hypot(pts[i].x() - 0.8, pts[i].y());
    const bool near_collar = std::abs(pts[i].z() - kLowerCollar) < 0.01 || pts[i].z() > kTopCollar - 0.01;
    if (d < kStemRadius + 0.003 && !near_collar) {
      ++stem;
      stem_ok += seg.labels[i] == kLabelStem;
    }
  }
  EXPECT_GT(stem, 120u);  // 60 mm of stem away from the collars, 7 samples every 3 mm
  EXPECT_EQ(stem_ok, stem);
  for (std::size_t i = 0; i < pts.size() && stem_ok != stem; ++i) {
    const double d = std::hypot(pts[i].x() - 0.8, pts[i].y());
    if (d < kStemRadius + 0.003 && seg.labels[i] != kLabelStem) ADD_FAILURE() << pts[i].transpose() << " label " << seg.labels[i];
  }
}

TEST(StemLeafSegmentation, ThesisStemSwallowsAnUprightWhorl) {
  const auto pts = analyticSeedling(1.67);  // upright, bending back over the axis
  SegmentationParams params;
  params.method = SegmentationMethod::Thesis;
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, params);
  // The whorl stands in the stem's column, so the column's top is the whorl's tip (its
  // base 3 mm above the top collar plus 120 mm of upright blade) and only two leaves remain:
  // the thesis method's known failure.
  ASSERT_TRUE(seg.stem_top_z.has_value());
  EXPECT_NEAR(*seg.stem_top_z, kTopCollar + 0.003 + 0.12, 0.01);
  EXPECT_EQ(seg.leaves.size(), 2u);
  // The robust method separates it.
  const StemLeafSegmentation robust = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_EQ(robust.leaves.size(), 3u);
  EXPECT_TRUE(robust.leaves.back().whorl);
  EXPECT_NEAR(*robust.stem_top_z, kTopCollar, 0.006);
}

TEST(StemLeafSegmentation, RobustCountsALeafUnfoldedAboveTheTopCollar) {
  // The seedling above, plus a short leaf that has unfolded out of the whorl 40 mm above the
  // top collar on the side away from the whorl's lean: 35 mm long, rising at 0.5 rad and
  // bending to 0.2, so it reaches about 32 mm beyond the stem (more than the 20 mm that make
  // an unfolded leaf, less than the 40 mm that would make it set the top collar).
  auto pts = analyticSeedling(1.5);
  const double z_unfolded = kTopCollar + 0.04;
  fx::append(pts, fx::ribbonLeaf(Eigen::Vector3d(0.8, -kStemRadius, z_unfolded), -0.5 * kPiTest, 0.5, 0.2, 0.035,
                                 0.012, 0.003, 0.001));
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 4u) << "two collared leaves, the unfolded leaf and the whorl";
  EXPECT_TRUE(seg.leaves[3].whorl);
  EXPECT_FALSE(seg.leaves[2].whorl);
  EXPECT_GT(seg.leaves[2].base_base.z(), kTopCollar + 0.02) << "the unfolded leaf, above the top collar";
  ASSERT_TRUE(seg.stem_top_z.has_value());
  EXPECT_NEAR(*seg.stem_top_z, kTopCollar, 0.006) << "the short unfolded leaf does not move the top collar";
  // With the unfolded-leaf rule off (reach threshold out of range) it is lumped into the whorl.
  SegmentationParams lumped = analyticParams();
  lumped.min_unfolded_reach_m = 1.0;
  EXPECT_EQ(segmentStemLeaves(pts, kSoil, lumped).leaves.size(), 3u);
}

TEST(StemLeafSegmentation, ABladeLeavingTheWhorlsTopIsTheWhorlsTip) {
  // The seedling plus a short flat blade like the unfolded leaf above, but leaving the stem
  // column at 90 % of the whorl's height above the top collar (the whorl rises about 120 mm):
  // the whorl's own tip bending away, not a leaf that unfolded below it (there the inner
  // leaves rise on beside it, as in the test above at a third of the height).
  auto pts = analyticSeedling(1.5);
  const std::size_t seedling_points = pts.size();
  fx::append(pts, fx::ribbonLeaf(Eigen::Vector3d(0.8, -kStemRadius, kTopCollar + 0.9 * 0.12), -0.5 * kPiTest, 0.5,
                                 0.2, 0.02, 0.012, 0.002, 0.001));
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 3u) << "two collared leaves and the whorl, the blade part of it";
  ASSERT_TRUE(seg.leaves[2].whorl);
  std::size_t blade_in_whorl = 0;
  for (std::size_t i = seedling_points; i < pts.size(); ++i) blade_in_whorl += seg.labels[i] == leafLabel(3);
  EXPECT_GE(blade_in_whorl, 9 * (pts.size() - seedling_points) / 10);
  EXPECT_NEAR(*seg.stem_top_z, kTopCollar, 0.006);
  // Without the rule it is a leaf that unfolded out of the whorl.
  SegmentationParams apart = analyticParams();
  apart.unfolded_max_base_share = 1;
  const StemLeafSegmentation without = segmentStemLeaves(pts, kSoil, apart);
  ASSERT_EQ(without.leaves.size(), 4u);
  EXPECT_FALSE(without.leaves[2].whorl);
  EXPECT_GT(without.leaves[2].base_base.z(), kTopCollar + 0.08);
}

TEST(StemLeafSegmentation, AForkedWhorlIsTheUnfoldingLeafAndTheNextOne) {
  // The seedling's upright whorl, and beside it the next leaf's tip: from the same base it
  // leans the other way and parts from the whorl within its first 20 mm.
  auto pts = analyticSeedling(1.5);
  const auto whorl_leaf = [&](double azimuth, double elevation, double length) {
    return fx::ribbonLeaf(Eigen::Vector3d(0.8, 0.0, kTopCollar + 0.003), azimuth, elevation, elevation - 0.2,
                          length, 0.006, 0.003, 0.001);
  };
  fx::append(pts, whorl_leaf(-0.5 * kPiTest, 1.3, 0.09));
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 4u);
  EXPECT_FALSE(seg.leaves[1].whorl);
  EXPECT_TRUE(seg.leaves[2].whorl);
  EXPECT_TRUE(seg.leaves[3].whorl);
  // Each whorl leaf lies on its own side of the stem (y > 0 the first ribbon, y < 0 the new),
  // but for a few points where they part.
  std::vector<bool> on_plus_side;
  for (std::size_t k : {2u, 3u}) {
    std::size_t pos = 0, far = 0;
    for (std::size_t i : seg.leaves[k].points) {
      if (std::abs(pts[i].y()) < 0.007) continue;  // near the stem they run together
      ++far;
      pos += pts[i].y() > 0;
    }
    ASSERT_GT(far, 20u) << k;
    EXPECT_GE(std::max(pos, far - pos), 9 * far / 10) << k << ": " << pos << " of " << far << " on the +y side";
    on_plus_side.push_back(2 * pos > far);
  }
  EXPECT_NE(on_plus_side[0], on_plus_side[1]);
  EXPECT_NEAR(*seg.stem_top_z, kTopCollar, 0.006);
  // As one whorl when the fork is not split.
  SegmentationParams one = analyticParams();
  one.split_whorl = false;
  EXPECT_EQ(segmentStemLeaves(pts, kSoil, one).leaves.size(), 3u);
  // A whorl that does not fork stays one leaf.
  EXPECT_EQ(segmentStemLeaves(analyticSeedling(1.5), kSoil, analyticParams()).leaves.size(), 3u);
}

TEST(StemLeafSegmentation, AShortFirstLeafBelowTheOthersIsALeaf) {
  // The seedling plus a first leaf 15 mm below the lower collar, on the side away from the
  // others: 24 mm long, rising at 0.7 rad and flattening to 0.5, so it reaches about 11 mm
  // beyond the trunk (radius plus margin): short of the 15 mm that make a leaf elsewhere.
  const auto first_leaf = [](double base_z, double elevation0, double elevation1, double length = 0.024) {
    return fx::ribbonLeaf(Eigen::Vector3d(0.8, -kStemRadius, base_z), -0.5 * kPiTest, elevation0, elevation1, length,
                          0.012, 0.0015, 0.001);
  };
  const auto withLeaf = [](std::vector<Eigen::Vector3f> leaf) {
    auto pts = analyticSeedling(1.5);
    fx::append(pts, leaf);
    return pts;
  };
  const auto pts = withLeaf(first_leaf(kLowerCollar - 0.015, 0.7, 0.5));
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 4u) << "the first leaf, two collared leaves and the whorl";
  EXPECT_NEAR(seg.leaves[0].base_base.z(), kLowerCollar - 0.015, 0.006);
  EXPECT_NEAR(*seg.stem_top_z, kTopCollar, 0.006) << "the short leaf does not move the top collar";
  // Its points out of the stem's reach are that leaf's, and are stem without the rule.
  SegmentationParams off = analyticParams();
  off.min_bottom_leaf_reach_m = 0;
  const StemLeafSegmentation without = segmentStemLeaves(pts, kSoil, off);
  EXPECT_EQ(without.leaves.size(), 3u);
  std::size_t out = 0, as_leaf = 0, as_stem_without = 0;
  for (std::size_t i = analyticSeedling(1.5).size(); i < pts.size(); ++i) {
    if (std::hypot(pts[i].x() - 0.8, pts[i].y()) < 0.015) continue;
    ++out;
    as_leaf += seg.labels[i] == leafLabel(1);
    as_stem_without += without.labels[i] == kLabelStem;
  }
  ASSERT_GT(out, 40u);
  EXPECT_GE(as_leaf, out - out / 20);
  EXPECT_GE(as_stem_without, out - out / 20);
  // Between the collars the same short blade is not told from a sheath's ragged edge, and
  // from the soil up it is the stem's foot with soil clutter (as on the simulated plants).
  EXPECT_EQ(segmentStemLeaves(withLeaf(first_leaf(0.5 * (kLowerCollar + kTopCollar), 0.7, 0.5, 0.02)), kSoil,
                              analyticParams()).leaves.size(), 3u);
  EXPECT_EQ(segmentStemLeaves(withLeaf(first_leaf(kSoil, 0.7, 0.5)), kSoil, analyticParams()).leaves.size(),
            3u);
}

TEST(StemLeafSegmentation, APlantTallerThanTheDesignHeightIsSegmentedAtThatHeight) {
  // The seedling grown four times (stem 20 mm across, 1 m tall), its samples 12 mm apart as
  // a scanner sees a large plant: farther apart than the 8 mm cluster linkage.
  constexpr double kGrowth = 4;
  std::vector<Eigen::Vector3f> tall = analyticSeedling(1.5);
  const Eigen::Vector3f soil(0, 0, static_cast<float>(kSoil));
  for (Eigen::Vector3f& p : tall) p = soil + (p - soil) * static_cast<float>(kGrowth);
  float top = 0;
  for (const Eigen::Vector3f& p : tall) top = std::max(top, p.z());

  const StemLeafSegmentation seg = segmentStemLeaves(tall, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 3u);
  EXPECT_TRUE(seg.leaves[2].whorl);
  // Shrunk to 0.5 m (its 99th height percentile) and grown back: the collars and the stem
  // in the tall plant's own metres.
  EXPECT_GT(seg.length_scale, 0.9 * (top - kSoil) / 0.5);
  EXPECT_LE(seg.length_scale, (top - kSoil) / 0.5);
  ASSERT_EQ(seg.warnings.size(), 1u);
  EXPECT_NE(seg.warnings[0].find("segmented shrunk"), std::string::npos) << seg.warnings[0];
  ASSERT_TRUE(seg.stem_top_z.has_value());
  EXPECT_NEAR(*seg.stem_top_z, kSoil + kGrowth * (kTopCollar - kSoil), kGrowth * 0.006);
  EXPECT_NEAR(seg.leaves[0].base_base.z(), kSoil + kGrowth * (kLowerCollar - kSoil), kGrowth * 0.006);
  EXPECT_NEAR(seg.stem->radius_m, kGrowth * kStemRadius, kGrowth * 0.002);
  EXPECT_NEAR(seg.stem->point_base.z(), kSoil, 1e-6);
  EXPECT_LT(std::hypot(seg.stem->point_base.x() - 0.8 * kGrowth, seg.stem->point_base.y()), kGrowth * 0.003);
  ASSERT_FALSE(seg.leaves[0].midrib_base.empty());
  EXPECT_GT(seg.leaves[0].midrib_base.back().x(), 0.8 * kGrowth + 0.1) << "the leaf reaches out";

  // At the lengths as they are, the samples fall apart.
  SegmentationParams as_is = analyticParams();
  as_is.design_plant_height_m = 0;
  const StemLeafSegmentation unscaled = segmentStemLeaves(tall, kSoil, as_is);
  EXPECT_EQ(unscaled.length_scale, 1);
  EXPECT_NE(unscaled.leaves.size(), 3u);
  // A plant within the design height is segmented as it is.
  EXPECT_EQ(segmentStemLeaves(analyticSeedling(1.5), kSoil, analyticParams()).length_scale, 1);
}

TEST(StemLeafSegmentation, EmptyAndSoilOnlyCloudsGiveWarningsNotCrashes) {
  for (const auto& pts : {std::vector<Eigen::Vector3f>{}, std::vector<Eigen::Vector3f>(50, Eigen::Vector3f(0.8f, 0, 0.1f))}) {
    for (auto method : {SegmentationMethod::Thesis, SegmentationMethod::Robust}) {
      SegmentationParams params;
      params.method = method;
      const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, params);
      EXPECT_TRUE(seg.leaves.empty());
      EXPECT_FALSE(seg.stem.has_value());
      EXPECT_EQ(seg.labels.size(), pts.size());
      ASSERT_FALSE(seg.warnings.empty());
    }
  }
}

TEST(StemLeafSegmentation, NoStemStillClustersLeaves) {
  // A lone horizontal blade: nothing stands vertical.
  const auto pts = fx::ribbonLeaf(Eigen::Vector3d(0.8, 0, 0.2), 0.0, 0.0, 0.0, 0.12, 0.02, 0.003);
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil);
  EXPECT_FALSE(seg.stem.has_value());
  EXPECT_EQ(seg.leaves.size(), 1u);
  ASSERT_FALSE(seg.warnings.empty());
  EXPECT_NE(seg.warnings.front().find("no near-vertical stem"), std::string::npos);
}

TEST(StemLeafSegmentation, UntrustedPointsDoNotShapeTheSegmentation) {
  auto pts = analyticSeedling(1.5);
  MergedCloud cloud;
  cloud.points_base = pts;
  cloud.confidence.assign(pts.size(), 1.0f);
  // A flying mixed pixel far from every organ: with low confidence it is no leaf of its own.
  cloud.points_base.emplace_back(0.80f, -0.15f, 0.30f);
  cloud.confidence.push_back(0.01f);
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil);
  EXPECT_EQ(seg.trusted_points, pts.size());
  EXPECT_EQ(seg.leaves.size(), 3u);
  cloud.confidence.back() = 1.0f;
  SegmentationParams params;
  params.min_leaf_points = 1;
  params.min_detached_leaf_points = 1;
  params.min_leaf_reach_m = 0;
  EXPECT_EQ(segmentStemLeaves(cloud, kSoil, params).leaves.size(), 4u) << "trusted, it would be";
}

TEST(StemLeafSegmentation, ATopLeafWithAHiddenBaseStillSetsTheTopCollar) {
  // The seedling with the top collared leaf's first 35 mm out from the stem hidden (an
  // occluder): its nearest point is then farther from the trunk than the 25 mm attach gap.
  auto pts = analyticSeedling(1.5);
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [](const Eigen::Vector3f& q) {
                             const double r = std::hypot(q.x() - 0.8, q.y());
                             return q.x() < 0.8f - kStemRadius && q.z() > kTopCollar - 0.01 && r < 0.035;
                           }),
            pts.end());
  const StemLeafSegmentation seg = segmentStemLeaves(pts, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 3u);
  ASSERT_TRUE(seg.stem_top_z.has_value());
  // The blade leaves its collar at 0.9 rad and flattens outwards, so over the hidden part it
  // rose less steeply than the 50 deg assumed: the estimate is low, but by millimetres, not
  // by the whole 70 mm internode down to the lower collar.
  EXPECT_LT(*seg.stem_top_z, kTopCollar + 0.002);
  EXPECT_GT(*seg.stem_top_z, kTopCollar - 0.015);
  SegmentationParams off = analyticParams();
  off.detached_insertion_elevation_rad = 0;
  const StemLeafSegmentation without = segmentStemLeaves(pts, kSoil, off);
  ASSERT_TRUE(without.stem_top_z.has_value());
  EXPECT_NEAR(*without.stem_top_z, kLowerCollar, 0.01) << "without the rule the lower leaf sets the collar";
}

TEST(StemLeafSegmentation, MixedPixelsRevealAThinWhorl) {
  // Above the top collar a whorl too thin for the camera: 11 samples 3 mm apart on the axis,
  // 2 of them trusted, the other 9 mixed pixels (confidence 0.3, below the 0.5 threshold).
  MergedCloud cloud;
  cloud.points_base = collaredSeedling();
  cloud.confidence.assign(cloud.points_base.size(), 1.0f);
  for (int k = 0; k < 11; ++k) {
    cloud.points_base.emplace_back(0.8f, 0.0f, static_cast<float>(kTopCollar + 0.006 + 0.003 * k));
    cloud.confidence.push_back(k == 3 || k == 10 ? 1.0f : 0.3f);
  }
  const StemLeafSegmentation seg = segmentStemLeaves(cloud, kSoil, analyticParams());
  ASSERT_EQ(seg.leaves.size(), 3u) << "two collared leaves and the whorl";
  EXPECT_TRUE(seg.leaves.back().whorl);
  EXPECT_EQ(seg.leaves.back().points.size(), 2u) << "only the trusted samples shape it";
  // Without the mixed pixels the 2 trusted samples are too few to be a leaf; nothing else
  // changes (the mixed pixels shape nothing).
  MergedCloud trusted_only = cloud;
  trusted_only.points_base.clear();
  trusted_only.confidence.clear();
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i) {
    if (cloud.confidence[i] < 0.5f) continue;
    trusted_only.points_base.push_back(cloud.points_base[i]);
    trusted_only.confidence.push_back(1.0f);
  }
  const StemLeafSegmentation without = segmentStemLeaves(trusted_only, kSoil, analyticParams());
  EXPECT_EQ(without.leaves.size(), 2u);
  ASSERT_TRUE(seg.stem_top_z && without.stem_top_z);
  EXPECT_DOUBLE_EQ(*seg.stem_top_z, *without.stem_top_z);
}

/// Simulated plants, the robust method on the merged, cropped views (mixed pixels left in:
/// the segmentation does not trust them), against the simulator's truth.
class SimulatedSegmentation : public ::testing::TestWithParam<int> {};

TEST_P(SimulatedSegmentation, LeafCountAndStemHeightNearTruth) {
  const int seed = GetParam();
  core::testing::TempDir dir("seg");
  const auto c = core::testing::simulateCase(core::testing::simParams(static_cast<devices::sim::GrowthStage>(2 + seed % 4)),
                                       static_cast<std::uint64_t>(seed), dir.path());
  const MergedCloud merged = mergeViews(c.session, {});
  const CropResult crop = cropToWorkspace(merged, c.session.manifest.workspace);
  ASSERT_TRUE(crop.soil_found);
  const StemLeafSegmentation seg = segmentStemLeaves(crop.plant, crop.soil_height_m);
  const PlantTruth& truth = c.plant.truth;
  // Over 60 benchmark plants 80 % had the exact count and the rest were off by one (a first
  // leaf hidden behind the pot rim, or a leaf cut in two).
  EXPECT_LE(std::abs(static_cast<int>(seg.leaves.size()) - truth.leaf_count), 1);
  ASSERT_TRUE(seg.stem_top_z.has_value());
  // The benchmark's median stem height error is 5 % and its 75th percentile 11.5 %; seeds 6
  // and 17 are in that tail (13 %, 15 %). 20 % fails when the top collar is taken from the
  // wrong leaf: one internode is 25 % or more of the stem.
  EXPECT_NEAR(*seg.stem_top_z - crop.soil_height_m, truth.stem_height_m, 0.20 * truth.stem_height_m);
  // Most trusted stem pixels (truth) are labelled stem.
  std::size_t stem = 0, stem_ok = 0;
  for (std::size_t i = 0; i < crop.plant.points_base.size(); ++i) {
    const std::uint32_t label = c.labels[crop.plant.view_index[i]].labels[crop.plant.pixel_index[i]];
    if (label != kLabelStem || crop.plant.confidence[i] < 0.5f) continue;
    ++stem;
    stem_ok += seg.labels[i] == kLabelStem;
  }
  ASSERT_GT(stem, 20u);
  EXPECT_GT(static_cast<double>(stem_ok) / static_cast<double>(stem), 0.8);
}

INSTANTIATE_TEST_SUITE_P(Seeds, SimulatedSegmentation, ::testing::Values(3, 6, 17));

}  // namespace
}  // namespace phenoarm::core
