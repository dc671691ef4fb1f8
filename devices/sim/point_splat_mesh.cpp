// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/point_splat_mesh.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/point_grid.h"

namespace phenoarm::devices::sim {

Mesh splatPoints(const std::vector<Eigen::Vector3f>& points,
                 const std::vector<std::uint32_t>& labels, const PointSplatParams& params) {
  Mesh mesh;
  if (points.empty() || labels.size() != points.size()) return mesh;
  // Cells about the point spacing of a dense scan; the grid adapts its search to any spacing.
  const core::PointGrid grid(points, 0.004f);
  const int k = std::max({params.normal_neighbours, params.radius_neighbours, 3});
  const int sides = std::max(3, params.sides);
  constexpr double kTwoPi = 6.28318530717958647692;
  std::vector<core::PointGrid::Neighbour> nb;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    grid.kNearest(p, k, static_cast<int>(i), nb);
    if (nb.size() < 3) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const std::size_t n_normal =
        std::min(nb.size(), static_cast<std::size_t>(params.normal_neighbours));
    for (std::size_t j = 0; j < n_normal; ++j)
      mean += points[static_cast<std::size_t>(nb[j].second)].cast<double>();
    mean /= static_cast<double>(n_normal);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < n_normal; ++j) {
      const Eigen::Vector3d d =
          points[static_cast<std::size_t>(nb[j].second)].cast<double>() - mean;
      cov += d * d.transpose();
    }
    const Eigen::Vector3d normal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
    double spacing = 0;
    const std::size_t n_radius =
        std::min(nb.size(), static_cast<std::size_t>(params.radius_neighbours));
    for (std::size_t j = 0; j < n_radius; ++j)
      spacing += std::sqrt(static_cast<double>(nb[j].first));
    spacing /= static_cast<double>(n_radius);
    const double r =
        std::clamp(params.radius_scale * spacing, params.min_radius_m, params.max_radius_m);

    const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
    const int centre = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(p);
    for (int s = 0; s < sides; ++s) {
      const double a = kTwoPi * s / sides;
      mesh.vertices.push_back(p + (r * (std::cos(a) * u + std::sin(a) * v)).cast<float>());
    }
    for (int s = 0; s < sides; ++s) {
      mesh.triangles.emplace_back(centre, centre + 1 + s, centre + 1 + (s + 1) % sides);
      mesh.labels.push_back(labels[i]);
      mesh.reflectivity.push_back(params.reflectivity);
    }
  }
  return mesh;
}

}  // namespace phenoarm::devices::sim
