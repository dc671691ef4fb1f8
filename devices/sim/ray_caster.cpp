// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/ray_caster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace phenoarm::devices::sim {

namespace {

constexpr int kBins = 16;
constexpr std::uint32_t kMaxLeafSize = 8;
// Below this depth SAH chooses freely; deeper, median splits bound the depth so the fixed
// traversal stack cannot overflow (depth <= kMaxSahDepth + log2(n)).
constexpr int kMaxSahDepth = 40;
constexpr int kStackSize = 128;
// Relative cost of one traversal step against one triangle test (Wald 2007 uses ~1).
constexpr float kTraversalCost = 1.0f;

struct Box {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());

  void grow(const Eigen::Vector3f& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void grow(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool empty() const { return lo.x() > hi.x(); }
  float halfArea() const {
    if (empty()) return 0.0f;
    const Eigen::Vector3f d = hi - lo;
    return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
  }
};

// Slab test; returns the entry distance, or +inf on a miss.
inline float rayBoxEntry(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                         const Eigen::Vector3f& origin, const Eigen::Vector3f& inv_dir, float t_min,
                         float t_max) {
  const Eigen::Array3f t0 = (lo - origin).array() * inv_dir.array();
  const Eigen::Array3f t1 = (hi - origin).array() * inv_dir.array();
  const Eigen::Array3f near = t0.min(t1);
  const Eigen::Array3f far = t0.max(t1);
  // std::max/min with the running interval first drop NaN from 0 * inf on a slab plane.
  const float enter = std::max(std::max(std::max(t_min, near.x()), near.y()), near.z());
  const float exit = std::min(std::min(std::min(t_max, far.x()), far.y()), far.z());
  return enter <= exit ? enter : std::numeric_limits<float>::infinity();
}

}  // namespace

std::optional<float> intersectTriangle(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                       const Eigen::Vector3f& v0, const Eigen::Vector3f& v1,
                                       const Eigen::Vector3f& v2, float t_min, float t_max) {
  const Eigen::Vector3f e1 = v1 - v0;
  const Eigen::Vector3f e2 = v2 - v0;
  const Eigen::Vector3f p = dir.cross(e2);
  const float det = e1.dot(p);
  if (det == 0.0f || !std::isfinite(det)) return std::nullopt;
  const float inv_det = 1.0f / det;
  const Eigen::Vector3f s = origin - v0;
  const float u = s.dot(p) * inv_det;
  if (u < 0.0f || u > 1.0f) return std::nullopt;
  const Eigen::Vector3f q = s.cross(e1);
  const float v = dir.dot(q) * inv_det;
  if (v < 0.0f || u + v > 1.0f) return std::nullopt;
  const float t = e2.dot(q) * inv_det;
  if (!(t > t_min && t < t_max)) return std::nullopt;
  return t;
}

struct RayCaster::BuildInput {
  std::vector<Box> bounds;
  std::vector<Eigen::Vector3f> centroids;
};

RayCaster::RayCaster(const Mesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  BuildInput input;
  input.bounds.resize(n);
  input.centroids.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) input.bounds[i].grow(mesh.vertices[static_cast<std::size_t>(t[k])]);
    input.centroids[i] = 0.5f * (input.bounds[i].lo + input.bounds[i].hi);
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  if (n > 0) {
    nodes_.reserve(2 * n);
    build(0, static_cast<std::uint32_t>(n), input);
  }
  v0_.resize(n);
  e1_.resize(n);
  e2_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i& t = mesh.triangles[order_[i]];
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    v0_[i] = a;
    e1_[i] = mesh.vertices[static_cast<std::size_t>(t[1])] - a;
    e2_[i] = mesh.vertices[static_cast<std::size_t>(t[2])] - a;
  }
}

void RayCaster::build(std::uint32_t begin, std::uint32_t end, const BuildInput& input) {
  // Explicit work list instead of recursion: (begin, end, depth, parent slot to patch).
  struct Task {
    std::uint32_t begin, end;
    int depth;
    std::int64_t parent;  ///< node whose `first` receives this node's index; -1 for none
  };
  std::vector<Task> tasks{{begin, end, 0, -1}};
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    const auto self = static_cast<std::uint32_t>(nodes_.size());
    if (task.parent >= 0) nodes_[static_cast<std::size_t>(task.parent)].first = self;

    Box box, cbox;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      box.grow(input.bounds[order_[i]]);
      cbox.grow(input.centroids[order_[i]]);
    }
    Node node;
    node.lo = box.lo;
    node.hi = box.hi;
    const std::uint32_t count = task.end - task.begin;
    const Eigen::Vector3f extent = cbox.hi - cbox.lo;

    // Best binned SAH split over all three axes.
    float best_cost = std::numeric_limits<float>::infinity();
    int best_axis = -1, best_bin = -1;
    if (task.depth < kMaxSahDepth && count > 2) {
      for (int axis = 0; axis < 3; ++axis) {
        if (!(extent[axis] > 0.0f)) continue;
        std::array<Box, kBins> bin_box;
        std::array<std::uint32_t, kBins> bin_count{};
        const float scale = kBins / extent[axis];
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
          const std::uint32_t tri = order_[i];
          const int b = std::min(
              kBins - 1, static_cast<int>((input.centroids[tri][axis] - cbox.lo[axis]) * scale));
          bin_box[b].grow(input.bounds[tri]);
          ++bin_count[b];
        }
        std::array<float, kBins> right_cost{};
        Box acc;
        std::uint32_t acc_n = 0;
        for (int b = kBins - 1; b > 0; --b) {
          acc.grow(bin_box[b]);
          acc_n += bin_count[b];
          right_cost[b] = acc.halfArea() * static_cast<float>(acc_n);
        }
        acc = Box();
        acc_n = 0;
        for (int b = 0; b < kBins - 1; ++b) {
          acc.grow(bin_box[b]);
          acc_n += bin_count[b];
          if (acc_n == 0 || acc_n == count) continue;
          const float cost = acc.halfArea() * static_cast<float>(acc_n) + right_cost[b + 1];
          if (cost < best_cost) {
            best_cost = cost;
            best_axis = axis;
            best_bin = b;
          }
        }
      }
      best_cost = kTraversalCost + best_cost / box.halfArea();
    }

    const bool sah_says_leaf = best_axis >= 0 && best_cost >= static_cast<float>(count);
    if (count <= 2 || (count <= kMaxLeafSize && (sah_says_leaf || best_axis < 0))) {
      node.first = task.begin;
      node.count = count;
      nodes_.push_back(node);
      continue;
    }

    std::uint32_t mid = task.begin;
    if (best_axis >= 0) {
      const float scale = kBins / extent[best_axis];
      const float lo = cbox.lo[best_axis];
      const auto it = std::partition(
          order_.begin() + task.begin, order_.begin() + task.end, [&](std::uint32_t tri) {
            const int b = std::min(
                kBins - 1, static_cast<int>((input.centroids[tri][best_axis] - lo) * scale));
            return b <= best_bin;
          });
      mid = static_cast<std::uint32_t>(it - order_.begin());
    }
    if (mid == task.begin || mid == task.end) {
      // Too large for a leaf but SAH found nothing (or bounded depth): split at the median
      // centroid along the widest centroid axis; coincident centroids split by position.
      int axis = 0;
      extent.maxCoeff(&axis);
      mid = task.begin + count / 2;
      std::nth_element(order_.begin() + task.begin, order_.begin() + mid, order_.begin() + task.end,
                       [&](std::uint32_t a, std::uint32_t b) {
                         return input.centroids[a][axis] < input.centroids[b][axis];
                       });
    }
    node.count = 0;
    nodes_.push_back(node);
    // Left child must come right after self, so it is popped first.
    tasks.push_back({mid, task.end, task.depth + 1, static_cast<std::int64_t>(self)});
    tasks.push_back({task.begin, mid, task.depth + 1, -1});
  }
}

std::optional<RayHit> RayCaster::intersect(const Eigen::Vector3f& origin,
                                           const Eigen::Vector3f& dir, float t_min,
                                           float t_max) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3f inv_dir = dir.cwiseInverse();
  float best_t = t_max;
  std::uint32_t best_tri = 0;
  bool found = false;

  std::array<std::uint32_t, kStackSize> stack;
  int top = 0;
  if (rayBoxEntry(nodes_[0].lo, nodes_[0].hi, origin, inv_dir, t_min, best_t) ==
      std::numeric_limits<float>::infinity())
    return std::nullopt;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        // Möller–Trumbore inline on the precomputed edges (same test as intersectTriangle).
        const Eigen::Vector3f p = dir.cross(e2_[i]);
        const float det = e1_[i].dot(p);
        if (det == 0.0f) continue;
        const float inv_det = 1.0f / det;
        const Eigen::Vector3f s = origin - v0_[i];
        const float u = s.dot(p) * inv_det;
        if (u < 0.0f || u > 1.0f) continue;
        const Eigen::Vector3f q = s.cross(e1_[i]);
        const float v = dir.dot(q) * inv_det;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float t = e2_[i].dot(q) * inv_det;
        if (t > t_min && t < best_t) {
          best_t = t;
          best_tri = i;
          found = true;
        }
      }
      continue;
    }
    const std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
    const std::uint32_t right = node.first;
    const float tl = rayBoxEntry(nodes_[left].lo, nodes_[left].hi, origin, inv_dir, t_min, best_t);
    const float tr =
        rayBoxEntry(nodes_[right].lo, nodes_[right].hi, origin, inv_dir, t_min, best_t);
    const float inf = std::numeric_limits<float>::infinity();
    // Push the farther child first so the nearer one is searched first and shrinks best_t.
    if (tl <= tr) {
      if (tr != inf) stack[top++] = right;
      if (tl != inf) stack[top++] = left;
    } else {
      if (tl != inf) stack[top++] = left;
      if (tr != inf) stack[top++] = right;
    }
  }
  if (!found) return std::nullopt;
  RayHit hit;
  hit.distance = best_t;
  hit.triangle = order_[best_tri];
  const Eigen::Vector3f n = e1_[best_tri].cross(e2_[best_tri]);
  const float len = n.norm();
  if (len > 0.0f) hit.normal = n / len;
  return hit;
}

}  // namespace phenoarm::devices::sim
