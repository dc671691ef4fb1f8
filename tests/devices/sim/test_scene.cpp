// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/scene.h"

#include <cmath>
#include <limits>
#include <optional>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/types.h"
#include "devices/sim/tof_camera_sim.h"

namespace phenoarm::devices::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The reflectivities the header documents, used here to tell the parts apart.
constexpr float kSoil = 0.20f;
constexpr float kWall = 0.80f;

Eigen::Vector3d vertex(const Mesh& m, int i) {
  return m.vertices[i].cast<double>();
}

Eigen::Vector3d normalOf(const Mesh& m, const Eigen::Vector3i& t) {
  return (vertex(m, t[1]) - vertex(m, t[0])).cross(vertex(m, t[2]) - vertex(m, t[0]));
}

/// Nearest hit distance along a ray (Moeller-Trumbore, both faces), brute force.
std::optional<double> castRay(const Mesh& m, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d a = vertex(m, t[0]);
    const Eigen::Vector3d e1 = vertex(m, t[1]) - a;
    const Eigen::Vector3d e2 = vertex(m, t[2]) - a;
    const Eigen::Vector3d p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = origin - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double dist = e2.dot(q) / det;
    if (dist > 1e-9 && dist < best) best = dist;
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

TEST(StationScene, SoilSurfaceHeightIsRimMinusSoilDepth) {
  SceneParams p;
  p.table_height_m = 0.70;
  p.pot_height_m = 0.20;
  p.soil_below_rim_m = 0.02;
  // Rim at 0.70 + 0.20 = 0.90, soil 0.02 below it.
  EXPECT_DOUBLE_EQ(soilSurfaceHeight(p), 0.88);
  // Defaults: -0.40 + 0.15 - 0.01 = -0.26 (the table below the arm's base).
  EXPECT_DOUBLE_EQ(soilSurfaceHeight(SceneParams{}), -0.26);
}

TEST(StationScene, EverythingIsBackground) {
  const Mesh m = buildStationScene(SceneParams{});
  ASSERT_FALSE(m.triangles.empty());
  ASSERT_EQ(m.labels.size(), m.triangles.size());
  ASSERT_EQ(m.reflectivity.size(), m.triangles.size());
  for (std::uint32_t label : m.labels) EXPECT_EQ(label, core::kLabelBackground);
  for (float r : m.reflectivity) {
    EXPECT_GT(r, 0.0f);
    EXPECT_LE(r, 1.0f);
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(t[c], 0);
      EXPECT_LT(t[c], static_cast<int>(m.vertices.size()));
    }
  }
}

TEST(StationScene, PotContainsBumpySoil) {
  SceneParams p;
  p.pot_center_xy = {0.6, -0.1};
  const Mesh m = buildStationScene(p);
  const double soil = soilSurfaceHeight(p);
  const double inner = potInnerRadiusAt(p, soil);
  double lo = 1e9, hi = -1e9;
  int soil_triangles = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (m.reflectivity[i] != kSoil) continue;
    ++soil_triangles;
    // Soil faces up.
    EXPECT_GT(normalOf(m, m.triangles[i]).z(), 0.0);
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d v = vertex(m, m.triangles[i][c]);
      const double r = (v.head<2>() - p.pot_center_xy).norm();
      EXPECT_LE(r, inner + 1e-6);  // inside the inner wall (float rounding)
      lo = std::min(lo, v.z());
      hi = std::max(hi, v.z());
      // Flat where the plant stands, so the stem base is on the soil.
      if (r < 0.015) {
        EXPECT_NEAR(v.z(), soil, 1e-6);
      }
    }
  }
  EXPECT_GT(soil_triangles, 1000);  // fine enough to show the bumps to a 3.4 mm footprint
  // Bumps of at most 1.5 mm, and some are there.
  EXPECT_GE(lo, soil - 0.0015 - 1e-6);
  EXPECT_LE(hi, soil + 0.0015 + 1e-6);
  EXPECT_GT(hi - lo, 0.001);
  // Between the table and the rim.
  EXPECT_GT(lo, p.table_height_m);
  EXPECT_LT(hi, p.table_height_m + p.pot_height_m);
}

TEST(StationScene, WallFacesTheArm) {
  SceneParams p;
  p.wall_x_m = 1.2;
  const Mesh m = buildStationScene(p);
  int wall_triangles = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (m.reflectivity[i] != kWall) continue;
    ++wall_triangles;
    const Eigen::Vector3d n = normalOf(m, m.triangles[i]).normalized();
    EXPECT_NEAR(n.x(), -1.0, 1e-9);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(vertex(m, m.triangles[i][c]).x(), 1.2, 1e-6);
  }
  EXPECT_GT(wall_triangles, 0);
}

TEST(StationScene, BackgroundFillsEveryViewOfTheArc) {
  // Cameras as the simulator's default arc: 0.8 m from a point 0.15 m above the soil,
  // 20 deg above it, azimuths -35..35 deg seen from the arm (which stands at -x).
  const SceneParams p;
  const Mesh m = buildStationScene(p);
  const TofCameraParams cam;
  const Eigen::Vector3d target(p.pot_center_xy.x(), p.pot_center_xy.y(),
                               soilSurfaceHeight(p) + 0.15);
  const double tx = std::tan(0.5 * cam.hfov_deg * kPi / 180.0);
  const double ty = std::tan(0.5 * cam.vfov_deg * kPi / 180.0);
  for (double az_deg : {-35.0, 0.0, 35.0}) {
    const double az = az_deg * kPi / 180.0;
    const double el = 20.0 * kPi / 180.0;
    const Eigen::Vector3d eye =
        target + 0.8 * Eigen::Vector3d(-std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az),
                                       std::sin(el));
    const Eigen::Vector3d forward = (target - eye).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    int missed = 0;
    // The image border (where the scene is thinnest) and a coarse grid inside it.
    for (int v = 0; v < cam.height; v += 1) {
      for (int u = 0; u < cam.width; u += (v == 0 || v == cam.height - 1) ? 4 : cam.width - 1) {
        const double x = (2.0 * (u + 0.5) / cam.width - 1.0) * tx;
        const double y = (2.0 * (v + 0.5) / cam.height - 1.0) * ty;
        const Eigen::Vector3d dir = (forward + x * right + y * down).normalized();
        const std::optional<double> hit = castRay(m, eye, dir);
        if (!hit || *hit > cam.max_range_m) ++missed;
      }
    }
    EXPECT_EQ(missed, 0) << "azimuth " << az_deg;
  }
}

TEST(StationScene, Deterministic) {
  const Mesh a = buildStationScene(SceneParams{});
  const Mesh b = buildStationScene(SceneParams{});
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
  EXPECT_EQ(a.reflectivity, b.reflectivity);
}

}  // namespace
}  // namespace phenoarm::devices::sim
