// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// Geodesic distance over a point set: shortest paths in the graph that links points closer
/// than `radius_m` (edge length = Euclidean distance), from every point whose entry in
/// `seed_distance` is finite (starting at that value; pass 0 for a root, infinity for the
/// rest). Parts cut off by an occluder are joined across gaps up to `max_gap_m` (0: never):
/// the unreached point cheapest to reach across a gap is linked, then paths relax from it.
/// Unreached points stay at infinity. Dijkstra on a uniform grid; O(n log n) plus O(n m)
/// per joined gap, m the unreached points.
std::vector<double> geodesicDistances(const std::vector<Eigen::Vector3f>& points, std::vector<double> seed_distance,
                                      double radius_m, double max_gap_m = 0);

}  // namespace phenoarm::core
