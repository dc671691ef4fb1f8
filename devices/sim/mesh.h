// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::devices::sim {

/// A triangle mesh of the simulated world in the base frame (metres), with an organ label
/// (core::kLabelBackground / kLabelStem / core::leafLabel(k)) and a diffuse reflectivity
/// (0..1, scales the ToF amplitude) per triangle.
struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
  std::vector<std::uint32_t> labels;       ///< one per triangle
  std::vector<float> reflectivity;         ///< one per triangle

  /// Appends `other`, re-indexing its triangles.
  void append(const Mesh& other);
};

}  // namespace phenoarm::devices::sim
