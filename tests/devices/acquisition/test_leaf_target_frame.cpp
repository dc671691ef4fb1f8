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
  const auto f = leafTargetFrame(analyticLeaf(0.03, -kNormal));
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
  const auto f = leafTargetFrame(analyticLeaf(0.0, kNormal));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_TRUE(f->triangle_degenerate);
  expectNear(f->T_base_leaf.linear().col(0), kNormal.cross(kChord), 1e-12);  // = +y
  expectNear(f->center(), kBase + kLength / 2 * kChord, 1e-12);
}

TEST(LeafTargetFrame, NormalTurnsTowardsAGivenViewpoint) {
  LeafFrameOptions o;
  o.viewpoint_base = kBase + kLength / 2 * kChord - 0.5 * kNormal;  // below the blade
  const auto f = leafTargetFrame(analyticLeaf(0.03, kNormal), o);
  ASSERT_TRUE(f) << f.error().message;
  expectNear(f->normal(), -kNormal, 1e-12);
  EXPECT_NEAR(f->T_base_leaf.linear().determinant(), 1.0, 1e-12);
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
