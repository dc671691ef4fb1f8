// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>

#include "core/result.h"
#include "core/types.h"

namespace phenoarm::core {

// All readers accept PCD v0.7 with DATA ascii, binary or binary_compressed, '#' comments,
// the named fields in any order and any other fields (skipped). They fail with NotFound when
// the file is absent, Io when it cannot be read, and InvalidInput naming the file and the
// problem: a named field missing or not of the type below (SIZE 4, COUNT 1), WIDTH*HEIGHT
// differing from POINTS, truncated or corrupt data, a bad ascii value or line count, an unknown
// DATA kind or header line. All writers write DATA binary, VIEWPOINT identity, to a temporary
// file in the same folder that is then renamed (a crash never leaves half a file), creating
// missing folders; they fail with Io, or InvalidInput when width*height != the point count.

/// Reads a depth view: fields x y z (float32, required), amplitude and confidence (float32,
/// optional). Without amplitude, `has_amplitude` is false and amplitude reads 0; without
/// confidence, confidence reads 1 (a sensor that reports none is taken at its word).
Result<Cloud> readViewPcd(const std::filesystem::path& path);

/// Writes a depth view with fields x y z amplitude confidence; an unorganised cloud with
/// `has_amplitude` false is written with x y z only (the spec allows that), so it reads back
/// the same. Bits are written as they are: NaN stays NaN.
Status writeViewPcd(const std::filesystem::path& path, const Cloud& cloud);

/// Reads a label image (field `label`, uint32), e.g. truth/view_NN_labels.pcd.
Result<LabelImage> readLabelPcd(const std::filesystem::path& path);

/// Writes a label image with the one field `label` (uint32).
Status writeLabelPcd(const std::filesystem::path& path, const LabelImage& labels);

/// Reads a labelled cloud, fields x y z (float32) label (uint32), e.g. results/segmented.pcd;
/// an organised file is read row by row.
Result<LabelledCloud> readLabelledCloudPcd(const std::filesystem::path& path);

/// Writes a labelled cloud (WIDTH = size, HEIGHT 1) with fields x y z label.
Status writeLabelledCloudPcd(const std::filesystem::path& path, const LabelledCloud& cloud);

}  // namespace phenoarm::core
