// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/point_splat_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/types.h"
#include "devices/sim/mesh_scan.h"
#include "devices/sim/ray_caster.h"
#include "devices/sim/scene.h"

namespace phenoarm::devices::sim {
namespace {

/// A 5 cm square of points in the plane z = 0.3 at 2 mm spacing, labelled as leaf 1.
std::vector<Eigen::Vector3f> plate(float z) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 25; ++i) {
    for (int j = 0; j <= 25; ++j) pts.emplace_back(0.002f * i, 0.002f * j, z);
  }
  return pts;
}

TEST(PointSplatMesh, OneDiscPerPointInThePointsPlaneWithItsLabel) {
  const auto pts = plate(0.3f);
  const std::vector<std::uint32_t> labels(pts.size(), core::leafLabel(1));
  PointSplatParams params;
  const Mesh mesh = splatPoints(pts, labels, params);
  ASSERT_EQ(mesh.triangles.size(), pts.size() * static_cast<std::size_t>(params.sides));
  ASSERT_EQ(mesh.labels.size(), mesh.triangles.size());
  ASSERT_EQ(mesh.reflectivity.size(), mesh.triangles.size());
  for (std::uint32_t l : mesh.labels) EXPECT_EQ(l, core::leafLabel(1));
  // The plate is flat, so every disc's normal is +-z and every vertex stays in its plane.
  for (const Eigen::Vector3f& v : mesh.vertices) EXPECT_NEAR(v.z(), 0.3f, 1e-6f);
}

TEST(PointSplatMesh, DiscsCloseTheGapsBetweenPoints) {
  const auto pts = plate(0.3f);
  const Mesh mesh = splatPoints(pts, std::vector<std::uint32_t>(pts.size(), core::kLabelStem));
  const RayCaster caster(mesh);
  // Vertical rays anywhere inside the plate hit it: the disc radius (mean distance to the
  // 6 nearest, >= 2 mm) exceeds half the diagonal of a grid square (1.41 mm).
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.001f, 0.049f);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3f o(u(rng), u(rng), 1.0f);
    const auto hit = caster.intersect(o, Eigen::Vector3f(0, 0, -1));
    ASSERT_TRUE(hit) << o.transpose();
    EXPECT_NEAR(hit->distance, 0.7f, 1e-5f);
  }
  // ... and a ray 1 cm beyond the edge misses (the discs do not spread further).
  EXPECT_FALSE(caster.intersect(Eigen::Vector3f(0.06f, 0.025f, 1), Eigen::Vector3f(0, 0, -1)));
}

TEST(PointSplatMesh, MismatchedLabelsGiveAnEmptyMesh) {
  const auto pts = plate(0.0f);
  EXPECT_TRUE(splatPoints(pts, {core::kLabelStem}).triangles.empty());
}

TEST(MeshScan, ScansAPlateAboveThePotFromEveryView) {
  const SimulatedSessionParams params;
  const float soil = static_cast<float>(soilSurfaceHeight(params.scene));
  // A 5 cm plate 20 cm above the soil over the pot axis, facing up (the cameras look down).
  std::vector<Eigen::Vector3f> pts = plate(soil + 0.2f);
  for (auto& p : pts)
    p += Eigen::Vector3f(static_cast<float>(params.scene.pot_center_xy.x()) - 0.025f,
                         static_cast<float>(params.scene.pot_center_xy.y()) - 0.025f, 0);
  const Mesh mesh = splatPoints(pts, std::vector<std::uint32_t>(pts.size(), core::leafLabel(1)));
  const MeshScan scan = scanMeshInStation(mesh, params, 7, "plate");
  ASSERT_EQ(scan.session.views.size(), params.views.azimuths_deg.size());
  ASSERT_EQ(scan.labels.size(), scan.session.views.size());
  EXPECT_EQ(scan.session.manifest.views.size(), scan.session.views.size());
  EXPECT_NEAR(scan.session.manifest.workspace.crop_min_base.z(), soil - 0.03, 1e-6);
  for (std::size_t v = 0; v < scan.labels.size(); ++v) {
    std::size_t hits = 0;
    for (std::uint32_t l : scan.labels[v].labels) hits += l == core::leafLabel(1);
    // About 200 pixels per view were measured (with the edge pixels it dominates, being
    // brighter and nearer than the soil behind). A dozen only checks that each view sees the
    // plate where it stands; the camera model has its own tests.
    EXPECT_GE(hits, 12u) << "view " << v;
    EXPECT_EQ(scan.session.views[v].width, static_cast<std::uint32_t>(params.camera.width));
  }
}

}  // namespace
}  // namespace phenoarm::devices::sim
