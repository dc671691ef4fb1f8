// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

void Mesh::append(const Mesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t.array() + offset);
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
  reflectivity.insert(reflectivity.end(), other.reflectivity.begin(), other.reflectivity.end());
}

}  // namespace phenoarm::devices::sim
