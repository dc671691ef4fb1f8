// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// Parameters of splitGeodesicBranches. Lengths in metres.
struct GeodesicBranchParams {
  double neighbour_radius_m = 0.008;  ///< graph edges; below level_m, so no level is skipped
  double level_m = 0.010;             ///< width of a geodesic level set
  /// A side branch becomes its own part only when it grows at least this long (geodesic)
  /// beyond the split, and does not rejoin the main branch (a gap in a blade is no branch).
  double min_branch_m = 0.03;
  double root_band_m = 0.005;  ///< roots: points within this of the smallest root distance
  std::size_t min_points = 6;  ///< a side branch needs this many points
};

/// Splits a cluster into the organs that grow out of its root, as the level-set skeletons of
/// Verroust and Lazarus (2000) and openalea phenomenal do: geodesic distance from the root
/// (the points nearest the stem by `root_distance`), level sets of level_m, their connected
/// components as skeleton nodes, each node's parent the node of the level below it touches
/// most. Following the deepest child gives the main branch; other children that grow at
/// least min_branch_m and end free are side branches, their whole subtrees one part each.
/// Root components that are not connected (two leaves touching a cluster's far part) start
/// parts of their own.
///
/// Returns parts as indices into `points`, the main branch of the deepest root first; points
/// not connected to the root join the part of their nearest connected point. One part when
/// nothing branches. Deterministic.
std::vector<std::vector<std::size_t>> splitGeodesicBranches(const std::vector<Eigen::Vector3f>& points,
                                                            const std::vector<double>& root_distance,
                                                            const GeodesicBranchParams& params = {});

}  // namespace phenoarm::core
