// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/ray_caster.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace phenoarm::devices::sim {
namespace {

using Eigen::Vector3f;

// Closest hit by testing every triangle: the reference the hierarchy must reproduce.
std::optional<RayHit> bruteForce(const Mesh& mesh, const Vector3f& o, const Vector3f& d) {
  std::optional<RayHit> best;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    const Vector3f& a = mesh.vertices[t[0]];
    const Vector3f& b = mesh.vertices[t[1]];
    const Vector3f& c = mesh.vertices[t[2]];
    const float t_max = best ? best->distance : std::numeric_limits<float>::infinity();
    if (const auto hit = intersectTriangle(o, d, a, b, c, 0.0f, t_max)) {
      best = RayHit{*hit, static_cast<std::uint32_t>(i), (b - a).cross(c - a).normalized()};
    }
  }
  return best;
}

Mesh randomTriangles(int n, float size, std::mt19937& rng) {
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
  std::uniform_real_distribution<float> off(-size, size);
  Mesh mesh;
  for (int i = 0; i < n; ++i) {
    const Vector3f c(pos(rng), pos(rng), pos(rng));
    for (int k = 0; k < 3; ++k) mesh.vertices.push_back(c + Vector3f(off(rng), off(rng), off(rng)));
    mesh.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
    mesh.labels.push_back(0);
    mesh.reflectivity.push_back(1.0f);
  }
  return mesh;
}

void expectSameAsBruteForce(const Mesh& mesh, int n_rays, std::mt19937& rng) {
  const RayCaster caster(mesh);
  std::uniform_real_distribution<float> pos(-1.5f, 1.5f);
  std::uniform_real_distribution<float> aim(-0.7f, 0.7f);
  int hits = 0;
  for (int r = 0; r < n_rays; ++r) {
    const Vector3f o(pos(rng), pos(rng), pos(rng));
    // Aim near the cloud of triangles so most rays hit something.
    const Vector3f d = (Vector3f(aim(rng), aim(rng), aim(rng)) - o).normalized();
    const auto expected = bruteForce(mesh, o, d);
    const auto got = caster.intersect(o, d);
    ASSERT_EQ(expected.has_value(), got.has_value()) << "ray " << r;
    if (!expected) continue;
    ++hits;
    EXPECT_EQ(expected->triangle, got->triangle) << "ray " << r;
    EXPECT_NEAR(expected->distance, got->distance, 1e-5f) << "ray " << r;
    EXPECT_LT((expected->normal - got->normal).norm(), 1e-5f) << "ray " << r;
  }
  // Guards against a test that passes because nothing is ever hit.
  EXPECT_GT(hits, n_rays / 4);
}

TEST(IntersectTriangle, HitsAtKnownDistanceFromBothSides) {
  const Vector3f a(-1, -1, 2), b(1, -1, 2), c(0, 1, 2);
  // The triangle lies in z = 2 and covers the z axis, so a ray up the axis hits at t = 2.
  const auto front = intersectTriangle(Vector3f::Zero(), Vector3f::UnitZ(), a, b, c, 0, 10);
  ASSERT_TRUE(front.has_value());
  EXPECT_FLOAT_EQ(*front, 2.0f);
  // From z = 5 looking down it is 3 away: triangles are two-sided.
  const auto back = intersectTriangle(Vector3f(0, 0, 5), -Vector3f::UnitZ(), a, b, c, 0, 10);
  ASSERT_TRUE(back.has_value());
  EXPECT_FLOAT_EQ(*back, 3.0f);
}

TEST(IntersectTriangle, MissesOutsideBehindParallelAndBeyondTmax) {
  const Vector3f a(-1, -1, 2), b(1, -1, 2), c(0, 1, 2);
  // (0.9, 0.9) is outside the triangle (the edge b-c passes x = 0.1 at y = 0.9).
  EXPECT_FALSE(intersectTriangle(Vector3f(0.9f, 0.9f, 0), Vector3f::UnitZ(), a, b, c, 0, 10));
  EXPECT_FALSE(intersectTriangle(Vector3f::Zero(), -Vector3f::UnitZ(), a, b, c, 0, 10));
  EXPECT_FALSE(intersectTriangle(Vector3f::Zero(), Vector3f::UnitX(), a, b, c, 0, 10));
  EXPECT_FALSE(intersectTriangle(Vector3f::Zero(), Vector3f::UnitZ(), a, b, c, 0, 1.5f));
  EXPECT_FALSE(intersectTriangle(Vector3f::Zero(), Vector3f::UnitZ(), a, b, c, 2.5f, 10));
}

TEST(RayCaster, EmptyMeshNeverHits) {
  const RayCaster caster{Mesh{}};
  EXPECT_EQ(caster.triangleCount(), 0u);
  EXPECT_FALSE(caster.intersect(Vector3f::Zero(), Vector3f::UnitZ()));
}

TEST(RayCaster, MatchesBruteForceOnRandomTriangles) {
  std::mt19937 rng(1234);
  const Mesh mesh = randomTriangles(3000, 0.08f, rng);
  const RayCaster caster(mesh);
  // A hierarchy that split nothing would be one leaf; with 3000 triangles and leaves of at
  // most 8 there must be at least 2 * 3000 / 8 - 1 nodes.
  EXPECT_GE(caster.nodeCount(), 749u);
  expectSameAsBruteForce(mesh, 4000, rng);
}

TEST(RayCaster, MatchesBruteForceOnLargeOverlappingTriangles) {
  // Large, heavily overlapping triangles make SAH splits poor and boxes overlap.
  std::mt19937 rng(99);
  expectSameAsBruteForce(randomTriangles(300, 0.9f, rng), 2000, rng);
}

TEST(RayCaster, HandlesCoincidentTriangles) {
  // 200 copies of the same triangle: all centroids coincide, forcing the median fallback.
  Mesh mesh;
  mesh.vertices = {Vector3f(-1, -1, 1), Vector3f(1, -1, 1), Vector3f(0, 1, 1)};
  for (int i = 0; i < 200; ++i) {
    mesh.triangles.emplace_back(0, 1, 2);
    mesh.labels.push_back(0);
    mesh.reflectivity.push_back(1.0f);
  }
  const RayCaster caster(mesh);
  const auto hit = caster.intersect(Vector3f::Zero(), Vector3f::UnitZ());
  ASSERT_TRUE(hit.has_value());
  EXPECT_FLOAT_EQ(hit->distance, 1.0f);  // the triangle lies in z = 1
  // (v1 - v0) x (v2 - v0) = (2,0,0) x (1,2,0) = (0,0,4): +z after normalising.
  EXPECT_LT((hit->normal - Vector3f::UnitZ()).norm(), 1e-6f);
}

TEST(RayCaster, RespectsRayInterval) {
  // Two parallel triangles at z = 1 and z = 2; t_min / t_max select which one is found.
  Mesh mesh;
  mesh.vertices = {Vector3f(-1, -1, 1), Vector3f(1, -1, 1), Vector3f(0, 1, 1),
                   Vector3f(-1, -1, 2), Vector3f(1, -1, 2), Vector3f(0, 1, 2)};
  mesh.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(3, 4, 5)};
  mesh.labels = {0, 0};
  mesh.reflectivity = {1, 1};
  const RayCaster caster(mesh);
  const auto near = caster.intersect(Vector3f::Zero(), Vector3f::UnitZ());
  ASSERT_TRUE(near);
  EXPECT_EQ(near->triangle, 0u);
  const auto far = caster.intersect(Vector3f::Zero(), Vector3f::UnitZ(), 1.5f);
  ASSERT_TRUE(far);
  EXPECT_EQ(far->triangle, 1u);
  EXPECT_FLOAT_EQ(far->distance, 2.0f);
  EXPECT_FALSE(caster.intersect(Vector3f::Zero(), Vector3f::UnitZ(), 0.0f, 0.5f));
}

}  // namespace
}  // namespace phenoarm::devices::sim
