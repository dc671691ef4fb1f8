// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/stem_tube.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace phenoarm::devices::sim {

using core::kPi;
namespace {

constexpr int kPointsAround = 24;
constexpr double kRingSpacingM = 0.002;

double meanRadius(const StemShape& stem, double axial_m) {
  return stem.radius_m * (1.0 - stem.taper * axial_m / stem.taper_length_m);
}

}  // namespace

Eigen::Vector3d stemAxisPoint(const StemShape& stem, double axial_m) {
  return stem.base_base + axial_m * stem.axis;
}

Eigen::Vector3d stemSurfacePoint(const StemShape& stem, double axial_m, double angle_rad) {
  const double r = meanRadius(stem, axial_m);
  const double root = std::sqrt(stem.ellipticity);
  const Eigen::Vector3d minor_dir = stem.axis.cross(stem.major_dir);
  return stemAxisPoint(stem, axial_m) + r * root * std::cos(angle_rad) * stem.major_dir +
         r / root * std::sin(angle_rad) * minor_dir;
}

double stemMeanDiameter(const StemShape& stem, double axial_m) {
  const double root = std::sqrt(stem.ellipticity);
  return meanRadius(stem, axial_m) * (root + 1.0 / root);
}

Mesh buildStemTube(const StemShape& stem, std::uint32_t label) {
  const int rings =
      1 + std::max(1, static_cast<int>(std::ceil((stem.top_m - stem.bottom_m) / kRingSpacingM)));
  Mesh mesh;
  for (int i = 0; i < rings; ++i) {
    const double axial = stem.bottom_m + (stem.top_m - stem.bottom_m) * i / (rings - 1);
    for (int j = 0; j < kPointsAround; ++j) {
      const double angle = 2.0 * kPi * j / kPointsAround;
      mesh.vertices.push_back(stemSurfacePoint(stem, axial, angle).cast<float>());
    }
  }
  // Winding chosen so that normals point out of the tube.
  for (int i = 0; i + 1 < rings; ++i) {
    for (int j = 0; j < kPointsAround; ++j) {
      const int a = i * kPointsAround + j;
      const int b = i * kPointsAround + (j + 1) % kPointsAround;
      const int c = a + kPointsAround;
      const int d = b + kPointsAround;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  const int centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(stemAxisPoint(stem, stem.top_m).cast<float>());
  const int top_ring = (rings - 1) * kPointsAround;
  for (int j = 0; j < kPointsAround; ++j) {
    mesh.triangles.emplace_back(top_ring + j, top_ring + (j + 1) % kPointsAround, centre);
  }
  mesh.labels.assign(mesh.triangles.size(), label);
  mesh.reflectivity.assign(mesh.triangles.size(), stem.reflectivity);
  return mesh;
}

}  // namespace phenoarm::devices::sim
