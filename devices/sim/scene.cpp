// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/scene.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/types.h"

namespace phenoarm::devices::sim {

using core::kPi;
namespace {

constexpr int kPotSegments = 128;     ///< 3.7 mm per segment at a 75 mm radius
constexpr double kPotRowM = 0.01;     ///< wall rows
constexpr double kSoilRingM = 0.004;  ///< soil rings
constexpr double kRimLipM = 0.004;    ///< the rim overhangs the outer wall by this much
constexpr double kLipDepthM = 0.010;  ///< the rim's skirt reaches this far down
constexpr double kSoilBumpM = 0.0015;
constexpr double kHalfSpanM = 3.0;  ///< table and wall half width in y
constexpr double kTableNearX = -0.6;
constexpr double kWallHeightM = 2.5;
constexpr float kTableReflectivity = 0.45f;
constexpr float kPotReflectivity = 0.30f;
constexpr float kSoilReflectivity = 0.20f;
constexpr float kWallReflectivity = 0.80f;

void addTriangle(Mesh& mesh, int a, int b, int c, float reflectivity) {
  mesh.triangles.emplace_back(a, b, c);
  mesh.labels.push_back(core::kLabelBackground);
  mesh.reflectivity.push_back(reflectivity);
}

int addVertex(Mesh& mesh, const Eigen::Vector3d& p) {
  mesh.vertices.push_back(p.cast<float>());
  return static_cast<int>(mesh.vertices.size()) - 1;
}

/// A quad a-b-c-d (counter-clockwise seen from the side its normal points to).
void addQuad(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d, float reflectivity) {
  const int ia = addVertex(mesh, a);
  const int ib = addVertex(mesh, b);
  const int ic = addVertex(mesh, c);
  const int id = addVertex(mesh, d);
  addTriangle(mesh, ia, ib, ic, reflectivity);
  addTriangle(mesh, ia, ic, id, reflectivity);
}

/// A surface of revolution about the pot axis through the profile (radius, z) points;
/// `outward` picks which side the normals face.
void addRevolved(Mesh& mesh, const SceneParams& p, const std::vector<Eigen::Vector2d>& profile,
                 bool outward, float reflectivity) {
  const int first = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector2d& rz : profile) {
    for (int j = 0; j < kPotSegments; ++j) {
      const double a = 2.0 * kPi * j / kPotSegments;
      addVertex(mesh, {p.pot_center_xy.x() + rz.x() * std::cos(a),
                       p.pot_center_xy.y() + rz.x() * std::sin(a), rz.y()});
    }
  }
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
    for (int j = 0; j < kPotSegments; ++j) {
      const int a = first + static_cast<int>(i) * kPotSegments + j;
      const int b = first + static_cast<int>(i) * kPotSegments + (j + 1) % kPotSegments;
      const int c = a + kPotSegments;
      const int d = b + kPotSegments;
      // Profile rising in z with angle counter-clockwise: (a, b, d) faces outwards.
      if (outward) {
        addTriangle(mesh, a, b, d, reflectivity);
        addTriangle(mesh, a, d, c, reflectivity);
      } else {
        addTriangle(mesh, a, d, b, reflectivity);
        addTriangle(mesh, a, c, d, reflectivity);
      }
    }
  }
}

double outerRadiusAt(const SceneParams& p, double z) {
  const double f = (z - p.table_height_m) / p.pot_height_m;
  return p.pot_bottom_radius_m + (p.pot_top_radius_m - p.pot_bottom_radius_m) * f;
}

/// Soil relief: fixed sines, faded to zero near the pot axis where the plant stands.
double soilBump(double dx, double dy) {
  const double r = std::hypot(dx, dy);
  const double fade = std::clamp((r - 0.015) / 0.015, 0.0, 1.0);
  const double relief = 0.5 * std::sin(97.0 * dx + 1.3) * std::sin(83.0 * dy + 0.4) +
                        0.3 * std::sin(211.0 * (dx + 0.6 * dy) + 2.1) +
                        0.2 * std::sin(173.0 * (dy - 0.4 * dx) + 0.7);
  return kSoilBumpM * fade * relief;
}

void addPot(Mesh& mesh, const SceneParams& p) {
  const double bottom = p.table_height_m;
  const double rim = p.table_height_m + p.pot_height_m;
  const double soil = soilSurfaceHeight(p);
  const int rows = std::max(1, static_cast<int>(std::ceil(p.pot_height_m / kPotRowM)));
  std::vector<Eigen::Vector2d> outer;
  for (int i = 0; i <= rows; ++i) {
    const double z = bottom + p.pot_height_m * i / rows;
    outer.emplace_back(outerRadiusAt(p, z), z);
  }
  addRevolved(mesh, p, outer, true, kPotReflectivity);
  // The rim: a flat ring over the wall, and a short skirt hanging from its outer edge.
  const double inner_top = potInnerRadiusAt(p, rim);
  const double lip = p.pot_top_radius_m + kRimLipM;
  addRevolved(mesh, p, {{lip, rim}, {inner_top, rim}}, true, kPotReflectivity);
  addRevolved(mesh, p, {{lip, rim - kLipDepthM}, {lip, rim}}, true, kPotReflectivity);
  // Inner wall from a little under the soil (its bumps reach the wall) up to the rim.
  const double inner_bottom = soil - 2.0 * kSoilBumpM;
  std::vector<Eigen::Vector2d> inner;
  const int inner_rows = std::max(1, static_cast<int>(std::ceil((rim - inner_bottom) / kPotRowM)));
  for (int i = 0; i <= inner_rows; ++i) {
    const double z = inner_bottom + (rim - inner_bottom) * i / inner_rows;
    inner.emplace_back(potInnerRadiusAt(p, z), z);
  }
  addRevolved(mesh, p, inner, false, kPotReflectivity);
}

void addSoil(Mesh& mesh, const SceneParams& p) {
  const double soil = soilSurfaceHeight(p);
  const double radius = potInnerRadiusAt(p, soil);
  const int rings = std::max(1, static_cast<int>(std::ceil(radius / kSoilRingM)));
  const Eigen::Vector2d c = p.pot_center_xy;
  const int centre = addVertex(mesh, {c.x(), c.y(), soil + soilBump(0, 0)});
  for (int i = 1; i <= rings; ++i) {
    const double r = radius * i / rings;
    for (int j = 0; j < kPotSegments; ++j) {
      const double a = 2.0 * kPi * j / kPotSegments;
      const double dx = r * std::cos(a);
      const double dy = r * std::sin(a);
      addVertex(mesh, {c.x() + dx, c.y() + dy, soil + soilBump(dx, dy)});
    }
  }
  for (int j = 0; j < kPotSegments; ++j) {
    addTriangle(mesh, centre, centre + 1 + j, centre + 1 + (j + 1) % kPotSegments,
                kSoilReflectivity);
  }
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < kPotSegments; ++j) {
      const int a = centre + 1 + (i - 1) * kPotSegments + j;
      const int b = centre + 1 + (i - 1) * kPotSegments + (j + 1) % kPotSegments;
      const int cc = a + kPotSegments;
      const int d = b + kPotSegments;
      addTriangle(mesh, a, cc, d, kSoilReflectivity);
      addTriangle(mesh, a, d, b, kSoilReflectivity);
    }
  }
}

}  // namespace

double soilSurfaceHeight(const SceneParams& params) {
  return params.table_height_m + params.pot_height_m - params.soil_below_rim_m;
}

double potInnerRadiusAt(const SceneParams& params, double z) {
  return outerRadiusAt(params, z) - kPotWallThicknessM;
}

Mesh buildStationScene(const SceneParams& params) {
  Mesh mesh;
  const double zt = params.table_height_m;
  const double xw = params.wall_x_m;
  addQuad(mesh, {kTableNearX, -kHalfSpanM, zt}, {xw, -kHalfSpanM, zt}, {xw, kHalfSpanM, zt},
          {kTableNearX, kHalfSpanM, zt}, kTableReflectivity);
  // The wall starts below the table top so no ray slips through the edge between them.
  const double wall_bottom = zt - 0.1;
  const double wall_top = zt + kWallHeightM;
  addQuad(mesh, {xw, -kHalfSpanM, wall_bottom}, {xw, -kHalfSpanM, wall_top},
          {xw, kHalfSpanM, wall_top}, {xw, kHalfSpanM, wall_bottom}, kWallReflectivity);
  addPot(mesh, params);
  addSoil(mesh, params);
  return mesh;
}

}  // namespace phenoarm::devices::sim
