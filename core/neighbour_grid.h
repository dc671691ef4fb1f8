// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// Fixed-radius neighbour search over a point set: a uniform grid of cubic cells, sorted by
/// cell key. For the few thousand points of a cleaned seedling it builds in well under a
/// millisecond and answers a query in a few microseconds, without PCL's template weight.
/// The grid keeps a reference to `points`: they must outlive it and stay unchanged.
class NeighbourGrid {
 public:
  /// Indexes `points` with cells of `cell_m` metres (> 0); queries with a radius up to
  /// cell_m visit 27 cells, larger radii more. Non-finite points are never returned.
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, float cell_m);

  /// Indices of the points within `radius_m` of `query` (inclusive), in no particular order,
  /// written to `out` (cleared first).
  void radiusSearch(const Eigen::Vector3f& query, float radius_m, std::vector<int>& out) const;

  /// Number of points within `radius_m` of `query`.
  int countWithin(const Eigen::Vector3f& query, float radius_m) const;

  const std::vector<Eigen::Vector3f>& points() const { return points_; }

 private:
  std::uint64_t keyOf(int ix, int iy, int iz) const;
  template <class F>
  void visit(const Eigen::Vector3f& query, float radius_m, F&& f) const;

  const std::vector<Eigen::Vector3f>& points_;
  float cell_m_;
  std::vector<std::uint64_t> keys_;    ///< sorted distinct cell keys
  std::vector<int> starts_;            ///< keys_.size() + 1 offsets into order_
  std::vector<int> order_;             ///< point indices grouped by cell
};

}  // namespace phenoarm::core
