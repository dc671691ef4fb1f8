// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/seeded_random.h"

#include <algorithm>
#include <cmath>

namespace phenoarm::devices::sim {

double SeededRandom::unit() {
  constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;
  return static_cast<double>(engine_() >> 11) * kTwoPowMinus53;
}

double SeededRandom::uniform(double lo, double hi) {
  return lo + (hi - lo) * unit();
}

double SeededRandom::normal(double mean, double sigma) {
  // 1 - unit() lies in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - unit();
  const double u2 = unit();
  const double two_pi = 6.283185307179586;
  return mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(two_pi * u2);
}

double SeededRandom::normalClipped(double mean, double sigma, double limit) {
  return std::clamp(normal(mean, sigma), mean - limit, mean + limit);
}

}  // namespace phenoarm::devices::sim
