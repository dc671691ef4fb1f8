// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Seeded level images for the GLCM and Haralick tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/image8.h"

namespace phenoarm::testing {

/// Uniform random levels 0..levels-1 (std::mt19937's sequence is fixed by the standard;
/// the modulo keeps it library-independent).
inline core::Image8 randomLevels(int w, int h, int levels, std::uint32_t seed) {
  core::Image8 img = core::Image8::zeros(w, h, 1);
  std::mt19937 rng(seed);
  for (auto& v : img.pixels) v = static_cast<std::uint8_t>(rng() % static_cast<unsigned>(levels));
  return img;
}

/// Vein-like texture: stripes along x plus noise, so directions differ (a leaf's parallel
/// veins make the 0 and 90 deg matrices different, which a test should see).
inline core::Image8 stripedLevels(int w, int h, int levels, std::uint32_t seed) {
  core::Image8 img = core::Image8::zeros(w, h, 1);
  std::mt19937 rng(seed);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double s = 0.5 + 0.35 * std::sin(y * 0.9) + 0.1 * std::sin(x * 0.05) +
                       0.05 * (static_cast<double>(rng() % 1000) / 1000.0 - 0.5);
      const int v = static_cast<int>(std::floor(std::clamp(s, 0.0, 0.999) * levels));
      img.at(x, y) = static_cast<std::uint8_t>(v);
    }
  }
  return img;
}

}  // namespace phenoarm::testing
