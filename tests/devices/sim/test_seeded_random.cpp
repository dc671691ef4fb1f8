// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/seeded_random.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace phenoarm::devices::sim {
namespace {

TEST(SeededRandom, UniformUsesTopBitsOfTheStandardEngine) {
  // The C++ standard fixes mt19937_64's output: the first draw for the default seed
  // 5489 is 14514284786278117030, so uniform(0, 1) is its top 53 bits / 2^53.
  SeededRandom rng(5489);
  const double expected = static_cast<double>(14514284786278117030ull >> 11) / 9007199254740992.0;
  EXPECT_EQ(rng.uniform(0.0, 1.0), expected);
  std::mt19937_64 engine(5489);
  engine();
  SeededRandom again(5489);
  again.uniform(0.0, 1.0);
  EXPECT_EQ(again.uniform(2.0, 4.0),
            2.0 + 2.0 * static_cast<double>(engine() >> 11) / 9007199254740992.0);
}

TEST(SeededRandom, NormalHasTheRequestedMoments) {
  SeededRandom rng(1);
  double sum = 0, sum_sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(3.0, 2.0);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  // Standard error of the mean 2 / sqrt(2e5) = 0.0045; 0.02 is > 4 of them.
  EXPECT_NEAR(mean, 3.0, 0.02);
  EXPECT_NEAR(sd, 2.0, 0.02);
}

TEST(SeededRandom, ClippedNormalStaysInItsLimits) {
  SeededRandom rng(2);
  for (int i = 0; i < 10000; ++i) {
    const double x = rng.normalClipped(0.0, 1.0, 0.5);  // sigma twice the limit: often clipped
    EXPECT_GE(x, -0.5);
    EXPECT_LE(x, 0.5);
  }
}

}  // namespace
}  // namespace phenoarm::devices::sim
