// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

#include "core/image8.h"
#include "core/result.h"

namespace phenoarm::core {

/// What co-occurrences to count. Defaults: the thesis's setting (distance 1, the four
/// directions 0, 45, 90, 135 deg) with 32 grey levels.
struct GlcmParams {
  int levels = 32;                ///< grey levels after quantisation, 2..256
  std::vector<int> distances{1};  ///< pixel distances, each >= 1
  /// Directions in radians, image convention of scikit-image: the neighbour of (row, col)
  /// is (row + round(sin a * d), col + round(cos a * d)), rounding half away from zero, so
  /// pi/2 looks one row down.
  std::vector<double> angles_rad{0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345};
  bool symmetric = true;  ///< count each pair both ways (P + P^T)
  bool normalise = true;  ///< divide each matrix by its sum (a matrix with no pairs stays 0)
};

/// Grey-level co-occurrence matrices, one per (distance, angle), as scikit-image's
/// graycomatrix(image, distances, angles, levels, symmetric, normed) but stored
/// [distance][angle][i][j] (row i = grey level of the reference pixel).
struct Glcm {
  int levels = 0;
  std::vector<int> distances;
  std::vector<double> angles_rad;
  std::vector<double> p;           ///< distances * angles * levels * levels values
  std::vector<std::size_t> pairs;  ///< pixel pairs counted per matrix (before symmetry)

  std::size_t offset(std::size_t d, std::size_t a) const {
    return (d * angles_rad.size() + a) * static_cast<std::size_t>(levels) * levels;
  }
  double at(std::size_t d, std::size_t a, int i, int j) const {
    return p[offset(d, a) + static_cast<std::size_t>(i) * levels + j];
  }
};

/// Quantises an 8-bit grey image to `levels` levels: floor(v * levels / 256), the uniform
/// binning that keeps level boundaries at the same grey values for every image. Fails for
/// a non-grey image or levels outside 2..256.
Result<Image8> quantiseGrey(const Image8& grey, int levels);

/// Counts co-occurrences in `levels_image` (1 channel, every value < params.levels). With a
/// `mask` (same size, 1 channel, non-zero = use), a pair counts only when both pixels are in
/// the mask, so a texture window on a leaf ignores the background. Fails with InvalidInput
/// for a wrong channel count, a value >= levels, a distance < 1, no angles or distances, or a
/// mask of another size.
Result<Glcm> computeGlcm(const Image8& levels_image, const GlcmParams& params = {},
                         const Image8* mask = nullptr);

}  // namespace phenoarm::core
