// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/leaf_blade.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace phenoarm::devices::sim {

using core::kPi;
namespace {

constexpr double kMinElevationRad = -80.0 * kPi / 180.0;

int segmentCount(const LeafBladeShape& shape) {
  return std::max(8, static_cast<int>(std::ceil(shape.length_m / kMidribStepM)));
}

double elevationAt(const LeafBladeShape& shape, double t) {
  return std::max(kMinElevationRad, shape.insertion_elevation_rad -
                                        shape.droop_rad * std::pow(t, shape.droop_exponent));
}

double azimuthAt(const LeafBladeShape& shape, double t) {
  return shape.azimuth_rad + shape.azimuth_drift_rad * t * t;
}

Eigen::Vector3d tangentAt(const LeafBladeShape& shape, double t) {
  const double el = elevationAt(shape, t);
  const double az = azimuthAt(shape, t);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

/// One half of the cross-section at signed arc distance d from the midrib: (lateral,
/// normal) offsets for a curve leaving at `fold` and turning at constant `curl` per metre.
Eigen::Vector2d crossSectionOffset(double d, double fold, double curl) {
  const double a = std::abs(d);
  const double sign = d < 0 ? -1.0 : 1.0;
  if (std::abs(curl * a) < 1e-9) return {d * std::cos(fold), a * std::sin(fold)};
  return {sign * (std::sin(fold + curl * a) - std::sin(fold)) / curl,
          (std::cos(fold) - std::cos(fold + curl * a)) / curl};
}

}  // namespace

double leafWidthAt(const LeafBladeShape& shape, double t) {
  const double w = shape.max_width_m;
  if (t <= shape.widest_at) {
    const double rise = std::sin(0.5 * kPi * t / shape.widest_at);
    return w * (shape.base_width_fraction + (1.0 - shape.base_width_fraction) * rise);
  }
  const double u = std::min(1.0, (t - shape.widest_at) / (1.0 - shape.widest_at));
  return w * std::max(0.0, std::cos(0.5 * kPi * std::pow(u, shape.tip_exponent)));
}

std::vector<Eigen::Vector3d> leafMidrib(const LeafBladeShape& shape) {
  const int n = segmentCount(shape);
  const double ds = shape.length_m / n;
  std::vector<Eigen::Vector3d> midrib;
  midrib.reserve(n + 1);
  midrib.push_back(shape.base_base);
  // Midpoint rule with a unit tangent: every segment is exactly ds long, so the polyline
  // length equals length_m up to rounding.
  for (int i = 0; i < n; ++i) {
    const double t_mid = (i + 0.5) / n;
    midrib.push_back(midrib.back() + ds * tangentAt(shape, t_mid));
  }
  return midrib;
}

LeafBlade buildLeafBlade(const LeafBladeShape& shape, std::uint32_t label) {
  LeafBlade blade;
  blade.midrib_base = leafMidrib(shape);
  const int n = static_cast<int>(blade.midrib_base.size()) - 1;
  const int half = kPointsAcrossBlade / 2;
  Mesh& mesh = blade.mesh;
  mesh.vertices.reserve(n * kPointsAcrossBlade + 1);

  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double s = t * shape.length_m;
    const double az = azimuthAt(shape, t);
    const Eigen::Vector3d tangent = tangentAt(shape, t);
    // The horizontal normal of the leaf's vertical plane; tangent x lateral points up.
    const Eigen::Vector3d lateral0(-std::sin(az), std::cos(az), 0.0);
    const Eigen::Vector3d up0 = tangent.cross(lateral0);
    const double twist = shape.twist_rad * std::pow(t, 1.3);
    const Eigen::Vector3d lateral = std::cos(twist) * lateral0 + std::sin(twist) * up0;
    const Eigen::Vector3d up = -std::sin(twist) * lateral0 + std::cos(twist) * up0;

    const double width = leafWidthAt(shape, t);
    blade.max_width_m = std::max(blade.max_width_m, width);
    const double roll = shape.roll_base_rad + (shape.roll_tip_rad - shape.roll_base_rad) * t;
    const double curl = width > 0 ? roll / width : 0.0;
    const double wave = shape.wave_amplitude_m * std::sin(kPi * t) *
                        std::sin(2.0 * kPi * s / shape.wave_length_m + shape.wave_phase_rad);
    for (int j = 0; j < kPointsAcrossBlade; ++j) {
      const double u = static_cast<double>(j - half) / half;
      const Eigen::Vector2d off = crossSectionOffset(0.5 * width * u, shape.fold_rad, curl);
      const double normal = off.y() + wave * u * u;
      const Eigen::Vector3d p = blade.midrib_base[i] + off.x() * lateral + normal * up;
      mesh.vertices.push_back(p.cast<float>());
    }
  }
  const int tip = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(blade.midrib_base.back().cast<float>());

  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j + 1 < kPointsAcrossBlade; ++j) {
      const int a = i * kPointsAcrossBlade + j;
      const int b = a + 1;
      const int c = a + kPointsAcrossBlade;
      const int d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  const int last = (n - 1) * kPointsAcrossBlade;
  for (int j = 0; j + 1 < kPointsAcrossBlade; ++j) {
    mesh.triangles.emplace_back(last + j, last + j + 1, tip);
  }
  mesh.labels.assign(mesh.triangles.size(), label);
  mesh.reflectivity.assign(mesh.triangles.size(), shape.reflectivity);
  return blade;
}

}  // namespace phenoarm::devices::sim
