// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

namespace phenoarm::core {

/// The one-to-one assignment of rows to columns that maximises the summed weight
/// (Kuhn-Munkres, the Hungarian method, with potentials: O(n^2 m)). `weight` is a rows x cols
/// matrix, row-major, every row the same length; rectangular is fine: with more rows than
/// columns some rows stay unassigned. Returns, per row, the assigned column or -1.
/// Deterministic. Throws std::invalid_argument on ragged rows (a bug in the caller).
std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weight);

}  // namespace phenoarm::core
