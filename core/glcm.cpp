// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/glcm.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace phenoarm::core {
namespace {

// scikit-image's _shared/interpolation.pxd round(): truncate r + 0.5 (or r - 0.5). Not
// std::lround: sin(pi/6) = 0.49999999999999994 plus 0.5 rounds to 1.0 in double, so
// scikit-image looks one row down at 30 deg where lround would give 0.
int roundLikeScikitImage(double r) {
  return static_cast<int>(r > 0.0 ? r + 0.5 : r - 0.5);
}

struct Offset {
  int dr = 0, dc = 0;
};

// The level image inside a border of one extra level, L ("no pixel"), which also replaces
// every pixel outside the mask. Every pixel then has each neighbour, and a pair counts exactly
// when neither of its levels is L: no edge or mask tests in the counting loop. 8-bit levels
// unless L = 256 leaves no 8-bit value for "no pixel".
template <typename Level>
struct PaddedLevels {
  std::vector<Level> levels;
  std::ptrdiff_t stride = 0;
  std::size_t first = 0;  ///< index of image pixel (0, 0)

  PaddedLevels(const Image8& img, const Image8* mask, int pad_r, int pad_c, Level no_pixel)
      : stride(img.width + 2 * pad_c) {
    levels.assign(static_cast<std::size_t>(stride) * (img.height + 2 * pad_r), no_pixel);
    first = static_cast<std::size_t>(pad_r * stride + pad_c);
    for (int r = 0; r < img.height; ++r) {
      const std::uint8_t* __restrict src = &img.pixels[static_cast<std::size_t>(r) * img.width];
      Level* __restrict dst = &levels[first + static_cast<std::size_t>(r * stride)];
      if (!mask) {
        std::copy(src, src + img.width, dst);
        continue;
      }
      const std::uint8_t* __restrict m = &mask->pixels[static_cast<std::size_t>(r) * img.width];
      for (int c = 0; c < img.width; ++c) dst[c] = m[c] ? src[c] : no_pixel;
    }
  }
};

// Counts the pairs of one offset, or of two at once. Two at once take one increment per
// pixel, in the joint histogram of (pixel, first neighbour, second neighbour), whose two
// marginals are the two matrices: that halves the increments, the cost that bounds this
// loop. 8-bit counters keep that table (33^3 bytes at 32 levels) in the L1 cache; a counter
// that wraps is noted and adds 256 afterwards. `Code` holds a code (16 bits whenever the
// table fits them: the compiler then vectorises the coding loop with 16-bit lanes).
// Adds to `counts`: n_offsets matrices of L x L.
template <typename Level, typename Code>
void countPairs(const PaddedLevels<Level>& img, int rows, int cols, int L, const Offset* offsets,
                std::size_t n_offsets, std::uint32_t* counts) {
  const bool joint = n_offsets == 2;
  const std::size_t B = static_cast<std::size_t>(L) + 1;  // the levels and "no pixel"
  const std::size_t first_weight = joint ? B * B : B;
  const std::ptrdiff_t off1 = offsets[0].dr * img.stride + offsets[0].dc;
  const std::ptrdiff_t off2 = joint ? offsets[1].dr * img.stride + offsets[1].dc : 0;
  const Code b = static_cast<Code>(B), w = static_cast<Code>(first_weight);
  std::vector<std::uint8_t> table(first_weight * B, 0);
  std::vector<Code> wrapped;
  std::vector<Code> code_buffer(static_cast<std::size_t>(cols));
  Code* __restrict code = code_buffer.data();
  for (int r = 0; r < rows; ++r) {
    const Level* __restrict x = &img.levels[img.first + static_cast<std::size_t>(r * img.stride)];
    const Level* __restrict n1 = x + off1;
    const Level* __restrict n2 = x + off2;
    if (joint) {
      for (int c = 0; c < cols; ++c) code[c] = static_cast<Code>(x[c] * w + n1[c] * b + n2[c]);
    } else {
      for (int c = 0; c < cols; ++c) code[c] = static_cast<Code>(x[c] * w + n1[c]);
    }
    for (int c = 0; c < cols; ++c) {
      if (++table[code[c]] == 0) wrapped.push_back(code[c]);
    }
  }

  // The marginals over levels 0..L-1: a pair with the "no pixel" level is no pair.
  const std::size_t no_pixel = B - 1;
  std::uint32_t* c1 = counts;
  std::uint32_t* c2 = counts + static_cast<std::size_t>(L) * L;
  for (std::size_t i = 0; i < no_pixel; ++i) {
    if (!joint) {
      for (std::size_t j = 0; j < no_pixel; ++j) c1[i * L + j] += table[i * B + j];
      continue;
    }
    for (std::size_t j = 0; j < B; ++j) {
      const std::uint8_t* by_k = &table[(i * B + j) * B];
      std::uint32_t sum = by_k[no_pixel];
      for (std::size_t k = 0; k < no_pixel; ++k) {
        sum += by_k[k];
        c2[i * L + k] += by_k[k];
      }
      if (j < no_pixel) c1[i * L + j] += sum;
    }
  }
  for (const Code v : wrapped) {
    const std::size_t i = v / first_weight, j = joint ? v / B % B : v % B, k = v % B;
    if (i == no_pixel) continue;
    if (j < no_pixel) c1[i * L + j] += 256;
    if (joint && k < no_pixel) c2[i * L + k] += 256;
  }
}

// All matrices, two offsets at a time while the joint table stays small (up to 39 levels).
template <typename Level, typename Code>
void countAllPairs(const Image8& img, const Image8* mask, int L, const std::vector<Offset>& offsets,
                   std::uint32_t* counts) {
  int pad_r = 0, pad_c = 0;
  for (const Offset& o : offsets) {
    pad_r = std::max(pad_r, std::abs(o.dr));
    pad_c = std::max(pad_c, std::abs(o.dc));
  }
  const PaddedLevels<Level> padded(img, mask, pad_r, pad_c, static_cast<Level>(L));
  const std::size_t group = L <= 39 ? 2 : 1;
  const std::size_t LL = static_cast<std::size_t>(L) * L;
  for (std::size_t i = 0; i < offsets.size(); i += group) {
    countPairs<Level, Code>(padded, img.height, img.width, L, &offsets[i],
                            std::min(group, offsets.size() - i), &counts[i * LL]);
  }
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
  const std::uint8_t top = *std::max_element(img.pixels.begin(), img.pixels.end());
  if (top >= params.levels) {
    return makeError(ErrorCode::InvalidInput,
                     "GLCM level image holds " + std::to_string(top) + " but levels is " +
                         std::to_string(params.levels) + "; quantise it first (quantiseGrey).");
  }

  Glcm g;
  g.levels = params.levels;
  g.distances = params.distances;
  g.angles_rad = params.angles_rad;
  const int L = params.levels;
  const std::size_t LL = static_cast<std::size_t>(L) * L;
  std::vector<Offset> offsets;
  for (int d : g.distances) {
    for (double a : g.angles_rad)
      offsets.push_back(
          {roundLikeScikitImage(std::sin(a) * d), roundLikeScikitImage(std::cos(a) * d)});
  }
  // Integer counts first: exact, and the same numbers scikit-image's uint32 loop produces.
  std::vector<std::uint32_t> counts(offsets.size() * LL, 0);
  if (L <= 255) {
    countAllPairs<std::uint8_t, std::uint16_t>(img, mask, L, offsets, counts.data());
  } else {
    countAllPairs<std::uint16_t, std::uint32_t>(img, mask, L, offsets, counts.data());
  }

  g.p.assign(offsets.size() * LL, 0.0);
  g.pairs.assign(offsets.size(), 0);
  for (std::size_t m = 0; m < offsets.size(); ++m) {
    const std::uint32_t* C = &counts[m * LL];
    double* P = &g.p[m * LL];
    std::size_t pairs = 0;
    for (std::size_t k = 0; k < LL; ++k) pairs += C[k];
    g.pairs[m] = pairs;
    for (int i = 0; i < L; ++i) {
      for (int j = 0; j < L; ++j) {
        double v = C[static_cast<std::size_t>(i) * L + j];
        if (params.symmetric) v += C[static_cast<std::size_t>(j) * L + i];
        P[static_cast<std::size_t>(i) * L + j] = v;
      }
    }
    const double sum = static_cast<double>(params.symmetric ? 2 * pairs : pairs);
    if (params.normalise && sum > 0.0) {
      for (std::size_t k = 0; k < LL; ++k) P[k] /= sum;
    }
  }
  return g;
}

}  // namespace phenoarm::core
