// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_skeleton.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/plant_fixtures.h"

namespace phenoarm::core {
namespace {

/// The analytic ribbons end square at full width, so nothing of them goes unseen: no tip
/// allowance (the default adds one for the tapering tips a ToF camera cannot see).
LeafSkeletonParams squareTip() {
  LeafSkeletonParams params;
  params.tip_allowance_m = 0;
  return params;
}


namespace fx = phenoarm::testing;
using fx::kPiTest;

constexpr double kLength = 0.20;  // a V4 leaf
constexpr double kWidth = 0.02;
constexpr double kStep = 0.003;  // about one ToF pixel at 0.8 m

StemAxis verticalStem(double radius) {
  StemAxis axis;
  axis.point_base = Eigen::Vector3d(0.8, 0.0, 0.14);
  axis.direction = Eigen::Vector3d::UnitZ();
  axis.radius_m = radius;
  return axis;
}

Eigen::Vector3d surfacePoint(const StemAxis& axis, double azimuth, double z) {
  return axis.pointAtHeight(z) + axis.radius_m * Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0);
}

class GeodesicSkeletonAtAzimuth : public ::testing::TestWithParam<double> {};

TEST_P(GeodesicSkeletonAtAzimuth, RibbonOfKnownLengthAnyAzimuth) {
  const double az = GetParam();
  const StemAxis stem = verticalStem(0.004);
  std::vector<Eigen::Vector3d> midrib;
  const auto pts = fx::ribbonLeaf(surfacePoint(stem, az, 0.22), az, 0.8, -0.4, kLength, kWidth, kStep, 0.001,
                                       &midrib);
  LeafBaseHint hint;
  hint.stem = stem;
  const auto skel = fitLeafSkeleton(pts, hint, squareTip());
  ASSERT_TRUE(skel.ok()) << skel.error().message;
  // The ribbon is built with exact arc length kLength; slice centroids of 1 mm noise and the
  // end slices' reach leave a few millimetres of error: 3 % of 200 mm is 6 mm.
  EXPECT_NEAR(skel->length_m, kLength, 0.03 * kLength);
  EXPECT_LT((skel->polyline_base.front() - midrib.front()).norm(), 0.006) << "base at the collar";
  EXPECT_LT((skel->polyline_base.back() - midrib.back()).norm(), 0.008) << "tip at the end";
}

INSTANTIATE_TEST_SUITE_P(Azimuths, GeodesicSkeletonAtAzimuth,
                         ::testing::Values(0.0, 0.25 * kPiTest, 0.5 * kPiTest, 0.75 * kPiTest, 1.1 * kPiTest,
                                           -0.6 * kPiTest));

TEST(LeafSkeleton, BaseHiddenNearTheStemIsExtendedToTheSurface) {
  const double az = 0.3;
  const StemAxis stem = verticalStem(0.005);
  std::vector<Eigen::Vector3d> midrib;
  const auto all = fx::ribbonLeaf(surfacePoint(stem, az, 0.2), az, 0.7, 0.2, kLength, kWidth, kStep, 0.0, &midrib);
  // Hide the first 20 mm of the blade (as the pot rim or the stem would).
  std::vector<Eigen::Vector3f> pts;
  for (const auto& p : all) {
    if ((p.cast<double>() - midrib.front()).norm() > 0.02) pts.push_back(p);
  }
  LeafBaseHint hint;
  hint.stem = stem;
  const auto skel = fitLeafSkeleton(pts, hint, squareTip());
  ASSERT_TRUE(skel.ok());
  // The first 20 mm bend little (elevation falls 0.05 rad over them), so a straight extension
  // along the first direction lands within a couple of millimetres of the collar.
  EXPECT_GT(skel->base_extension_m, 0.012);
  EXPECT_NEAR(stem.distance(skel->polyline_base.front()), stem.radius_m, 0.002);
  EXPECT_NEAR(skel->length_m, kLength, 0.03 * kLength);
}

TEST(LeafSkeleton, AnchorFixesTheBase) {
  const Eigen::Vector3d anchor(0.8, 0.0, 0.25);
  // An upright whorl leaf starting 10 mm above its anchor.
  const auto pts = fx::ribbonLeaf(anchor + Eigen::Vector3d(0, 0, 0.01), 0.0, 1.5, 1.3, 0.12, 0.008, kStep);
  LeafBaseHint hint;
  hint.anchor_base = anchor;
  const auto skel = fitLeafSkeleton(pts, hint, squareTip());
  ASSERT_TRUE(skel.ok());
  EXPECT_LT((skel->polyline_base.front() - anchor).norm(), 1e-9);
  // 10 mm from the anchor to the blade plus the 120 mm blade.
  EXPECT_NEAR(skel->length_m, 0.13, 0.005);
}

TEST(LeafSkeleton, ThesisFitAlongEitherPlanAxis) {
  for (double az : {0.0, 0.5 * kPiTest, 2.0}) {
    const StemAxis stem = verticalStem(0.004);
    const auto pts = fx::ribbonLeaf(surfacePoint(stem, az, 0.2), az, 0.6, 0.0, kLength, kWidth, kStep);
    LeafSkeletonParams params = squareTip();
    params.method = SkeletonMethod::Thesis;
    params.thesis_polynomial_order = 3;
    LeafBaseHint hint;
    hint.stem = stem;
    const auto skel = fitLeafSkeleton(pts, hint, params);
    ASSERT_TRUE(skel.ok()) << skel.error().message;
    // The arc is a function z(d) of the horizontal distance that a cubic follows closely.
    EXPECT_NEAR(skel->length_m, kLength, 0.03 * kLength) << "azimuth " << az;
  }
}

TEST(LeafSkeleton, ThesisFitRejectsAnUprightLeafAndABadOrder) {
  const auto upright = fx::ribbonLeaf(Eigen::Vector3d(0.8, 0, 0.2), 0.0, 1.5707, 1.5707, 0.1, 0.004, kStep);
  LeafSkeletonParams params = squareTip();
  params.method = SkeletonMethod::Thesis;
  EXPECT_FALSE(fitLeafSkeleton(upright, {}, params).ok());
  params.thesis_polynomial_order = 5;
  const auto flat = fx::ribbonLeaf(Eigen::Vector3d(0.8, 0, 0.2), 0.0, 0.3, 0.0, 0.1, 0.01, kStep);
  const auto skel = fitLeafSkeleton(flat, {}, params);
  ASSERT_FALSE(skel.ok());
  EXPECT_EQ(skel.error().code, ErrorCode::InvalidInput);
}

TEST(LeafSkeleton, TooFewPointsIsAnError) {
  const std::vector<Eigen::Vector3f> two{{0, 0, 0}, {0.01f, 0, 0}};
  const auto skel = fitLeafSkeleton(two, {}, squareTip());
  ASSERT_FALSE(skel.ok());
  EXPECT_EQ(skel.error().code, ErrorCode::InvalidInput);
}

TEST(LeafSkeleton, MixedPixelRaysFromTwoViewsRecoverAHiddenTip) {
  const StemAxis stem = verticalStem(0.004);
  std::vector<Eigen::Vector3d> midrib;
  const auto all = fx::ribbonLeaf(surfacePoint(stem, 0.0, 0.2), 0.0, 0.3, 0.3, 0.15, 0.01, 0.002, 0.0, &midrib);
  // The last 30 mm are seen only as mixed pixels: their points fly 0.3 m behind the tip
  // along the rays of two cameras, which still pass through the tip.
  std::vector<Eigen::Vector3f> body;
  RaySamples rays;
  const std::vector<Eigen::Vector3d> cams{{0.1, -0.45, 0.5}, {0.1, 0.45, 0.5}};
  for (const auto& p : all) {
    const auto pr = projectOntoSkeleton(midrib, p.cast<double>());
    if (pr.arc_m <= 0.12) {
      body.push_back(p);
      continue;
    }
    if (pr.offset.norm() > 0.0015) continue;  // the samples next to the midrib, one ray per camera
    for (int v = 0; v < 2; ++v) {
      const Eigen::Vector3d dir = (p.cast<double>() - cams[v]).normalized();
      rays.points_base.push_back((p.cast<double>() + 0.3 * dir).cast<float>());
      rays.origins_base.push_back(cams[v].cast<float>());
      rays.view_index.push_back(v);
    }
  }
  LeafBaseHint hint;
  hint.stem = stem;
  LeafSkeletonParams params = squareTip();
  params.max_tip_extension_m = 0.05;  // off by default; this test is about what it does
  const auto without = fitLeafSkeleton(body, hint, params);
  const auto with = fitLeafSkeleton(body, hint, params, &rays);
  ASSERT_TRUE(without.ok() && with.ok());
  // Without rays the skeleton stops about 30 mm short; with them it follows the consensus
  // of both views to the tip, within a step of the search (8 mm).
  EXPECT_LT(without->length_m, 0.125);
  EXPECT_GT(with->tip_extension_m, 0.02);
  EXPECT_NEAR(with->length_m, 0.15, 0.008);
}

TEST(LeafSkeleton, PolylineHelpers) {
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}};
  EXPECT_DOUBLE_EQ(polylineLength(line), 0.2);
  EXPECT_TRUE(pointAtArc(line, 0.15).isApprox(Eigen::Vector3d(0.1, 0.05, 0)));
  EXPECT_TRUE(pointAtArc(line, 5.0).isApprox(line.back())) << "clamped at the end";
  const SkeletonProjection pr = projectOntoSkeleton(line, Eigen::Vector3d(0.12, 0.03, 0));
  EXPECT_NEAR(pr.arc_m, 0.13, 1e-12);  // 0.1 along the first segment, 0.03 up the second
  EXPECT_TRUE(pr.offset.isApprox(Eigen::Vector3d(0.02, 0, 0)));
  EXPECT_EQ(pr.segment, 1u);
}

}  // namespace
}  // namespace phenoarm::core
