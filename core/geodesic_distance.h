// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// The graph linking points closer than a radius (edge length = Euclidean distance), built
/// once so that several shortest-path searches over the same points share it. Compressed
/// adjacency; a few microseconds per point to build.
class RadiusGraph {
 public:
  /// Links every pair of finite points of `points` within `radius_m`. Keeps a reference to
  /// `points`: they must outlive the graph and stay unchanged.
  RadiusGraph(const std::vector<Eigen::Vector3f>& points, double radius_m);

  /// Geodesic distances from every point whose entry in `seed_distance` is finite (starting
  /// at that value; 0 for a root, infinity for the rest), by Dijkstra. Parts cut off by an
  /// occluder are joined across gaps up to `max_gap_m` (0: never): the unreached point
  /// cheapest to reach across a gap is linked, then paths relax from it, until none is
  /// within reach. Unreached points stay at infinity.
  std::vector<double> distances(std::vector<double> seed_distance, double max_gap_m = 0) const;

  /// Neighbours of point i (excluding i).
  const int* neighboursBegin(std::size_t i) const { return adj_.data() + start_[i]; }
  const int* neighboursEnd(std::size_t i) const { return adj_.data() + start_[i + 1]; }

 private:
  void relax(std::vector<double>& g, const std::vector<int>& sources) const;

  const std::vector<Eigen::Vector3f>& points_;
  std::vector<int> start_;  ///< points + 1 offsets into adj_
  std::vector<int> adj_;
};

/// One-off geodesic distances: RadiusGraph(points, radius_m).distances(...).
std::vector<double> geodesicDistances(const std::vector<Eigen::Vector3f>& points, std::vector<double> seed_distance,
                                      double radius_m, double max_gap_m = 0);

}  // namespace phenoarm::core
