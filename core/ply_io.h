// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace phenoarm::core {

/// Reads the vertex positions of an ASCII PLY file (format ascii 1.0), e.g. one organ of a
/// seg4maize plant. The vertex element must have scalar properties named x, y and z (any
/// numeric type, in any order, among other scalar properties, which are skipped); comment
/// and obj_info lines and elements other than vertex are allowed (elements before the
/// vertex element are skipped line by line, so they may hold lists). Coordinates are
/// returned in the file's own units, in file order.
///
/// Fails with NotFound when the file is absent, Io when it cannot be read, Unsupported for a
/// binary PLY (convert it to ASCII), and InvalidInput naming the file and the line for a
/// missing "ply" magic or end_header, a missing vertex element or x/y/z property, a list
/// property on the vertex element, a vertex line with too few or non-numeric or non-finite
/// values, or fewer vertex lines than the header declares (a truncated file).
Result<std::vector<Eigen::Vector3d>> readPlyVertices(const std::filesystem::path& path);

}  // namespace phenoarm::core
