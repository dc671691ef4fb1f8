// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// The closest intersection of a ray with a mesh.
struct RayHit {
  float distance = 0.0f;       ///< along the ray, in units of the (unit) direction: metres
  std::uint32_t triangle = 0;  ///< index into Mesh::triangles
  /// Unit geometric normal of the triangle, (v1 - v0) x (v2 - v0) normalised; it follows the
  /// winding, so it may face away from the ray (triangles are two-sided).
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
};

/// Möller–Trumbore ray/triangle test (Möller & Trumbore 1997, "Fast, minimum storage
/// ray-triangle intersection"), two-sided. Returns the ray parameter t of the hit when it lies
/// in (t_min, t_max), else nullopt. Degenerate triangles and rays parallel to the plane miss.
std::optional<float> intersectTriangle(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                       const Eigen::Vector3f& v0, const Eigen::Vector3f& v1,
                                       const Eigen::Vector3f& v2, float t_min, float t_max);

/// A bounding-volume hierarchy over a mesh's triangles for closest-hit ray queries, built
/// with the binned surface-area heuristic (Wald 2007, "On fast construction of SAH-based
/// bounding volume hierarchies"). The caster copies the geometry it needs, so the mesh may
/// go away afterwards. Queries are const and safe from several threads at once.
class RayCaster {
 public:
  /// Builds the hierarchy; O(n log n) in the triangle count. Triangle indices in hits refer
  /// to `mesh.triangles`.
  explicit RayCaster(const Mesh& mesh);

  /// Closest hit with t in (t_min, t_max) along origin + t * dir; nullopt when none. `dir`
  /// should be unit length for `distance` to be metres.
  std::optional<RayHit> intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                  float t_min = 0.0f,
                                  float t_max = std::numeric_limits<float>::infinity()) const;

  /// Number of triangles the caster holds (that of the mesh it was built from).
  std::size_t triangleCount() const { return v0_.size(); }
  /// Number of hierarchy nodes (for diagnostics and tests).
  std::size_t nodeCount() const { return nodes_.size(); }

 private:
  struct Node {
    Eigen::Vector3f lo;
    Eigen::Vector3f hi;
    /// Leaf: first index into order_. Inner node: index of the right child (the left child
    /// directly follows its parent).
    std::uint32_t first = 0;
    std::uint32_t count = 0;  ///< leaf: triangle count; 0 marks an inner node
  };

  struct BuildInput;
  void build(std::uint32_t begin, std::uint32_t end, const BuildInput& input);

  // Triangles in BVH leaf order: vertex 0 and the two edges, as Möller–Trumbore wants them.
  std::vector<Eigen::Vector3f> v0_, e1_, e2_;
  std::vector<std::uint32_t> order_;  ///< leaf position -> original triangle index
  std::vector<Node> nodes_;
};

}  // namespace phenoarm::devices::sim
