// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// How splatPoints turns a point cloud into a surface the ray caster can hit.
struct PointSplatParams {
  int normal_neighbours = 10;  ///< the disc's normal: smallest principal axis of these neighbours
  /// Disc radius = this times the mean distance to the radius_neighbours nearest points:
  /// large enough that the discs of a scanned surface overlap (no holes for rays to pass
  /// through), small enough not to bridge the gap between two leaves.
  double radius_scale = 1.0;
  int radius_neighbours = 6;
  double min_radius_m = 0.0005;
  double max_radius_m = 0.01;
  int sides = 6;               ///< the disc is a regular polygon of this many triangles
  float reflectivity = 0.62f;  ///< of a maize leaf or stem (see maize_plant.cpp: 0.50-0.70)
};

/// A mesh of small discs, one per point, facing along the point's estimated normal (PCA of
/// its neighbours), each with the point's label: a dense scanned plant (e.g. a seg4maize
/// plant in the base frame, metres) as a surface the virtual time-of-flight camera can
/// render. Non-finite points are skipped. `labels` has one entry per point. Deterministic.
Mesh splatPoints(const std::vector<Eigen::Vector3f>& points,
                 const std::vector<std::uint32_t>& labels, const PointSplatParams& params = {});

}  // namespace phenoarm::devices::sim
