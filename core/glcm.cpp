// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/glcm.h"

#include <cmath>
#include <string>

namespace phenoarm::core {
namespace {

// scikit-image's _shared/interpolation.pxd round(): truncate r + 0.5 (or r - 0.5). Not
// std::lround: sin(pi/6) = 0.49999999999999994 plus 0.5 rounds to 1.0 in double, so
// scikit-image looks one row down at 30 deg where lround would give 0.
int roundLikeScikitImage(double r) {
  return static_cast<int>(r > 0.0 ? r + 0.5 : r - 0.5);
}

}  // namespace

Result<Image8> quantiseGrey(const Image8& grey, int levels) {
  if (grey.channels != 1 || grey.empty()) {
    return makeError(ErrorCode::InvalidInput, "quantiseGrey needs a non-empty 1-channel image.");
  }
  if (levels < 2 || levels > 256) {
    return makeError(ErrorCode::InvalidInput,
                     "GLCM grey levels must be 2..256, got " + std::to_string(levels) + ".");
  }
  Image8 out = grey;
  for (auto& v : out.pixels) v = static_cast<std::uint8_t>(static_cast<int>(v) * levels / 256);
  return out;
}

Result<Glcm> computeGlcm(const Image8& img, const GlcmParams& params, const Image8* mask) {
  if (img.channels != 1 || img.empty()) {
    return makeError(ErrorCode::InvalidInput, "GLCM needs a non-empty 1-channel level image.");
  }
  if (params.levels < 2 || params.levels > 256) {
    return makeError(ErrorCode::InvalidInput,
                     "GLCM grey levels must be 2..256, got " + std::to_string(params.levels) + ".");
  }
  if (params.distances.empty() || params.angles_rad.empty()) {
    return makeError(ErrorCode::InvalidInput, "GLCM needs at least one distance and one angle.");
  }
  for (int d : params.distances) {
    if (d < 1) return makeError(ErrorCode::InvalidInput, "GLCM distances must be >= 1 pixel.");
  }
  if (mask && (mask->width != img.width || mask->height != img.height || mask->channels != 1)) {
    return makeError(ErrorCode::InvalidInput, "GLCM mask must be 1 channel and the image's size.");
  }
  for (auto v : img.pixels) {
    if (v >= params.levels) {
      return makeError(ErrorCode::InvalidInput,
                       "GLCM level image holds " + std::to_string(v) + " but levels is " +
                           std::to_string(params.levels) + "; quantise it first (quantiseGrey).");
    }
  }

  Glcm g;
  g.levels = params.levels;
  g.distances = params.distances;
  g.angles_rad = params.angles_rad;
  const std::size_t L = static_cast<std::size_t>(params.levels);
  g.p.assign(g.distances.size() * g.angles_rad.size() * L * L, 0.0);
  g.pairs.assign(g.distances.size() * g.angles_rad.size(), 0);

  // Integer counts first: exact, and the same numbers scikit-image's uint32 loop produces.
  // Four tables, one per pixel column mod 4, summed after the loop: neighbouring pixels of a
  // smooth image hit the same bin, and one table would make each increment wait for the last.
  constexpr std::size_t kTables = 4;
  std::vector<std::uint32_t> tables(kTables * L * L);
  std::vector<std::uint32_t> counts(L * L);
  const int rows = img.height, cols = img.width;
  for (std::size_t di = 0; di < g.distances.size(); ++di) {
    for (std::size_t ai = 0; ai < g.angles_rad.size(); ++ai) {
      const double a = g.angles_rad[ai];
      const int d = g.distances[di];
      const int dr = roundLikeScikitImage(std::sin(a) * d);
      const int dc = roundLikeScikitImage(std::cos(a) * d);
      std::fill(tables.begin(), tables.end(), 0u);
      std::size_t pairs = 0;
      const int r0 = std::max(0, -dr), r1 = std::min(rows, rows - dr);
      const int c0 = std::max(0, -dc), c1 = std::min(cols, cols - dc);
      for (int r = r0; r < r1; ++r) {
        const std::uint8_t* row = &img.pixels[static_cast<std::size_t>(r) * cols];
        const std::uint8_t* nrow = &img.pixels[static_cast<std::size_t>(r + dr) * cols];
        const std::uint8_t* mrow =
            mask ? &mask->pixels[static_cast<std::size_t>(r) * cols] : nullptr;
        const std::uint8_t* nmrow =
            mask ? &mask->pixels[static_cast<std::size_t>(r + dr) * cols] : nullptr;
        const std::uint8_t* nrow_c = nrow + dc;
        if (!mask) {
          int c = c0;
          for (; c + 3 < c1; c += 4) {
            ++tables[0 * L * L + static_cast<std::size_t>(row[c]) * L + nrow_c[c]];
            ++tables[1 * L * L + static_cast<std::size_t>(row[c + 1]) * L + nrow_c[c + 1]];
            ++tables[2 * L * L + static_cast<std::size_t>(row[c + 2]) * L + nrow_c[c + 2]];
            ++tables[3 * L * L + static_cast<std::size_t>(row[c + 3]) * L + nrow_c[c + 3]];
          }
          for (; c < c1; ++c) ++tables[static_cast<std::size_t>(row[c]) * L + nrow_c[c]];
          pairs += static_cast<std::size_t>(std::max(0, c1 - c0));
          continue;
        }
        for (int c = c0; c < c1; ++c) {
          if (mrow[c] == 0 || nmrow[c + dc] == 0) continue;
          ++tables[static_cast<std::size_t>(row[c]) * L + nrow_c[c]];
          ++pairs;
        }
      }
      for (std::size_t k = 0; k < L * L; ++k)
        counts[k] = tables[k] + tables[L * L + k] + tables[2 * L * L + k] + tables[3 * L * L + k];
      g.pairs[di * g.angles_rad.size() + ai] = pairs;
      double* P = &g.p[g.offset(di, ai)];
      for (std::size_t i = 0; i < L; ++i) {
        for (std::size_t j = 0; j < L; ++j) {
          double v = counts[i * L + j];
          if (params.symmetric) v += counts[j * L + i];
          P[i * L + j] = v;
        }
      }
      if (params.normalise) {
        double sum = 0.0;
        for (std::size_t k = 0; k < L * L; ++k) sum += P[k];
        if (sum > 0.0) {
          for (std::size_t k = 0; k < L * L; ++k) P[k] /= sum;
        }
      }
    }
  }
  return g;
}

}  // namespace phenoarm::core
