// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <random>

namespace phenoarm::devices::sim {

/// A seeded random source that gives the same numbers with every standard library.
/// std::mt19937_64's output sequence is fixed by the C++ standard, but the standard
/// distributions are not, so the conversions to uniform and normal draws live here.
/// Not thread-safe; one instance per generated object.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform draw in [lo, hi), from the top 53 bits of one engine output.
  double uniform(double lo, double hi);

  /// Normal draw (Box-Muller, the second variate is discarded), two engine outputs.
  double normal(double mean, double sigma);

  /// Normal draw clamped to [mean - limit, mean + limit].
  double normalClipped(double mean, double sigma, double limit);

 private:
  double unit();  ///< [0, 1)

  std::mt19937_64 engine_;
};

}  // namespace phenoarm::devices::sim
