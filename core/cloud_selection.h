// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/view_merge.h"

namespace phenoarm::core {

/// The points of `cloud` at `indices`, in that order, with every per-point array
/// (view_index, pixel_index, confidence, amplitude) kept parallel; the sample counters
/// (raw, invalid, rejected) are copied unchanged. A per-point array that is empty in
/// `cloud` stays empty (hand-built clouds may carry positions only). Throws
/// std::out_of_range for an index past the end and std::invalid_argument when a non-empty
/// per-point array's size differs from points_base's: both are bugs in the caller.
MergedCloud selectPoints(const MergedCloud& cloud, const std::vector<std::size_t>& indices);

/// The points of `cloud` whose `keep` entry is non-zero, in their original order, as
/// selectPoints above. Throws std::invalid_argument when keep.size() != cloud size.
MergedCloud selectPoints(const MergedCloud& cloud, const std::vector<std::uint8_t>& keep);

/// Indices of the non-zero entries of `mask`, ascending.
std::vector<std::size_t> maskToIndices(const std::vector<std::uint8_t>& mask);

}  // namespace phenoarm::core
