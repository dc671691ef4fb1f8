// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/leaf_target_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace phenoarm::devices {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Chord 30 deg above +x in the x-z plane; the upper-side normal is perpendicular to it in
/// that plane, so the across-leaf direction is +y.
const Eigen::Vector3d kChord(std::cos(kPi / 6), 0, std::sin(kPi / 6));
const Eigen::Vector3d kNormal(-std::sin(kPi / 6), 0, std::cos(kPi / 6));
const Eigen::Vector3d kBase(0.8, 0.05, -0.15);
constexpr double kLength = 0.3;

/// A leaf whose midrib lies in the chord-normal plane, raised by `arch` sin(pi s / L) along
/// the normal; 21 samples, symmetric, so the arc-length midpoint is the middle sample at
/// s = L / 2, raised by `arch`.
core::LeafTraits analyticLeaf(double arch, std::optional<Eigen::Vector3d> normal) {
  core::LeafTraits leaf;
  leaf.index = 4;
  for (int i = 0; i <= 20; ++i) {
    const double s = kLength * i / 20;
    leaf.skeleton_base.push_back(kBase + s * kChord + arch * std::sin(kPi * s / kLength) * kNormal);
  }
  leaf.center_normal_base = normal;
  return leaf;
}

/// The thesis's frame: the centre at the plain skeleton midpoint (no end-bias correction).
LeafFrameOptions thesisOptions() {
  LeafFrameOptions o;
  o.base_overshoot_m = 0;
  o.tip_shortfall_m = 0;
  return o;
}

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << ", expected " << b.transpose();
}

TEST(PolylineMidpoint, HalfTheArcLength) {
  // Lengths 1 and 3: half of 4 lies 1 into the second segment.
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {1, 0, 0}, {1, 3, 0}};
  expectNear(polylineMidpoint(p), Eigen::Vector3d(1, 1, 0), 1e-12);
}

TEST(LeafTargetFrame, ArchedTiltedLeafGivesTheAnalyticFrame) {
  // The normal is given flipped: the frame must turn it to the upper side (z > 0).
  const auto f = leafTargetFrame(analyticLeaf(0.03, -kNormal), thesisOptions());
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_FALSE(f->triangle_degenerate);
  const Eigen::Matrix3d R = f->T_base_leaf.linear();
  // Triangle normal (mid - first) x (last - first) = arch L (normal x chord) = +y.
  expectNear(f->triangle_normal, Eigen::Vector3d::UnitY(), 1e-12);
  expectNear(R.col(0), Eigen::Vector3d::UnitY(), 1e-12);
  expectNear(R.col(1), kNormal.cross(Eigen::Vector3d::UnitY()), 1e-12);  // = -chord
  expectNear(R.col(1), -kChord, 1e-12);
  expectNear(R.col(2), kNormal, 1e-12);
  expectNear(f->center(), kBase + kLength / 2 * kChord + 0.03 * kNormal, 1e-12);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(LeafTargetFrame, TiltedSurfaceNormalIsKeptAndTheTriangleNormalOrthogonalised) {
  // The blade rolled 10 deg about the chord: z follows the measured normal, x stays in the
  // plane of +y and that normal, perpendicular to it.
  const Eigen::Vector3d n = Eigen::AngleAxisd(10 * kPi / 180, kChord) * kNormal;
  const auto f = leafTargetFrame(analyticLeaf(0.03, n));
  ASSERT_TRUE(f) << f.error().message;
  const Eigen::Matrix3d R = f->T_base_leaf.linear();
  expectNear(R.col(2), n, 1e-12);
  EXPECT_NEAR(R.col(0).dot(n), 0, 1e-12);
  expectNear(R.col(0), Eigen::AngleAxisd(10 * kPi / 180, kChord) * Eigen::Vector3d::UnitY(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(LeafTargetFrame, StraightSkeletonUsesNormalCrossChord) {
  const auto f = leafTargetFrame(analyticLeaf(0.0, kNormal), thesisOptions());
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_TRUE(f->triangle_degenerate);
  expectNear(f->T_base_leaf.linear().col(0), kNormal.cross(kChord), 1e-12);  // = +y
  expectNear(f->center(), kBase + kLength / 2 * kChord, 1e-12);
}

TEST(LeafCentreOnSkeleton, PointAtHalfTheLengthPlusHalfTheEndBiases) {
  // Segments 0.1 and 0.3 m: (0.4 + 0.02 + 0.06) / 2 = 0.24 m lies 0.14 m into the second.
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.3, 0}};
  expectNear(leafCentreOnSkeleton(p, 0.02, 0.06), Eigen::Vector3d(0.1, 0.14, 0), 1e-12);
  expectNear(leafCentreOnSkeleton(p, 0, 0), polylineMidpoint(p), 1e-12);
  // Biases larger than the skeleton clamp the centre to its ends.
  expectNear(leafCentreOnSkeleton(p, 0, 1.0), p.back(), 1e-12);
  expectNear(leafCentreOnSkeleton(p, 0, -1.0), p.front(), 1e-12);
}

TEST(LeafTargetFrame, CentreIsTheTrueMidpointOfASkeletonWithTheDefaultEndBiases) {
  // A straight ribbon leaf of true length 0.3 m along kChord from kBase. Its skeleton, as the
  // pipeline measures one, starts base_overshoot before the true base (inside the stem) and
  // stops tip_shortfall short of the true tip. The frame centre must be the TRUE midpoint,
  // kBase + 0.15 m along the chord; the plain skeleton midpoint lies (overshoot + shortfall)
  // / 2 = 4.5 mm (defaults) towards the base, which the thesis options reproduce.
  const LeafFrameOptions o;
  const double start = -o.base_overshoot_m, end = kLength - o.tip_shortfall_m;
  core::LeafTraits leaf;
  leaf.index = 2;
  for (int i = 0; i <= 20; ++i)
    leaf.skeleton_base.push_back(kBase + (start + (end - start) * i / 20) * kChord);
  leaf.center_normal_base = kNormal;
  const auto f = leafTargetFrame(leaf);
  ASSERT_TRUE(f) << f.error().message;
  const Eigen::Vector3d true_centre = kBase + kLength / 2 * kChord;
  expectNear(f->center(), true_centre, 1e-12);
  const auto thesis = leafTargetFrame(leaf, thesisOptions());
  ASSERT_TRUE(thesis) << thesis.error().message;
  EXPECT_NEAR((true_centre - thesis->center()).dot(kChord),
              (o.base_overshoot_m + o.tip_shortfall_m) / 2, 1e-12);
  EXPECT_GT(o.base_overshoot_m + o.tip_shortfall_m, 0.004);  // the defaults correct something
  // The whorl leaf keeps the plain midpoint (its skeleton is anchored, its biases differ).
  leaf.whorl = true;
  const auto whorl = leafTargetFrame(leaf);
  ASSERT_TRUE(whorl) << whorl.error().message;
  expectNear(whorl->center(), thesis->center(), 1e-12);
}

TEST(LeafTargetFrame, NormalTurnsTowardsAGivenViewpoint) {
  LeafFrameOptions o;
  o.viewpoint_base = kBase + kLength / 2 * kChord - 0.5 * kNormal;  // below the blade
  const auto f = leafTargetFrame(analyticLeaf(0.03, kNormal), o);
  ASSERT_TRUE(f) << f.error().message;
  expectNear(f->normal(), -kNormal, 1e-12);
  EXPECT_NEAR(f->T_base_leaf.linear().determinant(), 1.0, 1e-12);
}

TEST(LeafTargetFrame, RolledWhorlFacesTheViewpointSideOnItsBroadSideWhenThatFacesIt) {
  // An upright whorl leaf in front of the arm (the viewpoint above the arm base, at -x).
  core::LeafTraits whorl;
  whorl.index = 5;
  whorl.whorl = true;
  for (int i = 0; i <= 10; ++i) whorl.skeleton_base.push_back({0.8, 0.0, -0.2 + 0.015 * i});
  LeafFrameOptions o;
  o.viewpoint_base = Eigen::Vector3d(0, 0, 0.6);
  const Eigen::Vector3d arm_side(-1, 0, 0);
  // Its broad side 30 deg from the arm's direction (given pointing away): kept, turned to the arm.
  whorl.center_normal_base = Eigen::Vector3d(std::cos(kPi / 6), -std::sin(kPi / 6), 0);
  auto f = leafTargetFrame(whorl, o);
  ASSERT_TRUE(f) << f.error().message;
  expectNear(f->normal(), -*whorl.center_normal_base, 1e-12);
  // 80 deg off: the camera could not reach round to it; the arm's side instead.
  whorl.center_normal_base = Eigen::Vector3d(std::cos(kPi * 80 / 180), std::sin(kPi * 80 / 180), 0);
  f = leafTargetFrame(whorl, o);
  ASSERT_TRUE(f) << f.error().message;
  expectNear(f->normal(), arm_side, 1e-12);
  // No normal measured (too few points at the centre): the arm's side.
  whorl.center_normal_base.reset();
  f = leafTargetFrame(whorl, o);
  ASSERT_TRUE(f) << f.error().message;
  expectNear(f->normal(), arm_side, 1e-12);
  EXPECT_NEAR(f->T_base_leaf.linear().col(0).z(), 0, 1e-12);  // image x across the roll, level
  // Without a viewpoint there is no side to face.
  EXPECT_FALSE(leafTargetFrame(whorl));
}

TEST(LeafTargetFrame, BadInputIsAnErrorNamingTheLeaf) {
  core::LeafTraits two = analyticLeaf(0.03, kNormal);
  two.skeleton_base.resize(2);
  const auto short_skeleton = leafTargetFrame(two);
  ASSERT_FALSE(short_skeleton);
  EXPECT_NE(short_skeleton.error().message.find("Leaf 4"), std::string::npos);
  EXPECT_NE(short_skeleton.error().message.find("at least 3"), std::string::npos);

  const auto missing = leafTargetFrame(analyticLeaf(0.03, std::nullopt));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("missing"), std::string::npos);

  EXPECT_FALSE(leafTargetFrame(analyticLeaf(0.03, Eigen::Vector3d::Zero())));
  EXPECT_FALSE(leafTargetFrame(analyticLeaf(0.03, Eigen::Vector3d(NAN, 0, 1))));
  // A normal along the triangle normal leaves no second axis.
  EXPECT_FALSE(leafTargetFrame(analyticLeaf(0.03, Eigen::Vector3d::UnitY())));
  // A straight skeleton with the normal along the midrib neither.
  EXPECT_FALSE(leafTargetFrame(analyticLeaf(0.0, kChord)));
}

}  // namespace
}  // namespace phenoarm::devices
