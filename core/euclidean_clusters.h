// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// Euclidean cluster extraction, as PCL's EuclideanClusterExtraction (Rusu 2009): the
/// connected components of the graph that links points of `subset` (indices into `points`)
/// closer than `tolerance_m`. Returns the clusters as indices into `points`, largest first
/// (ties keep their discovery order). Deterministic; non-finite points form no links.
std::vector<std::vector<std::size_t>> euclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                        const std::vector<std::size_t>& subset,
                                                        double tolerance_m);

}  // namespace phenoarm::core
