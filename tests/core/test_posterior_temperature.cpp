// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/posterior_temperature.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

using phenoarm::core::applyTemperature;
using phenoarm::core::fitTemperature;
using phenoarm::core::positiveLogOdds;

TEST(PosteriorTemperature, DividesTheLogOdds) {
  // (0.9, 0.1): log-odds ln 9; at T = 2, ln 3: (0.75, 0.25).
  const auto p = applyTemperature({0.9, 0.1}, 2.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], 0.75, 1e-12);
  EXPECT_NEAR(p[1], 0.25, 1e-12);
  EXPECT_EQ(applyTemperature({0.9, 0.1}, 1.0), (std::vector<double>{0.9, 0.1}));
  EXPECT_NEAR(positiveLogOdds({0.1, 0.9}, 1), std::log(9.0), 1e-12);
  // A posterior that underflowed to 0 stays ordered and finite.
  const auto q = applyTemperature({1.0, 0.0}, 10.0);
  EXPECT_GT(q[1], 0.0);
  EXPECT_LT(q[1], 1e-20);
  EXPECT_NEAR(q[0] + q[1], 1.0, 1e-12);
}

// Calls whose log-odds are 20 times too large: truth drawn from sigmoid(t), the model says
// 20 t. The fit recovers about 20 and lowers the log loss.
TEST(PosteriorTemperature, FitRecoversAnOverconfidentScale) {
  std::mt19937 rng(3);
  std::normal_distribution<double> t_of(0.0, 2.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> z;
  std::vector<bool> y;
  for (int i = 0; i < 4000; ++i) {
    const double t = t_of(rng);
    y.push_back(u(rng) < 1.0 / (1.0 + std::exp(-t)));
    z.push_back(20.0 * t);
  }
  auto fit = fitTemperature(z, y);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  EXPECT_NEAR(fit->temperature, 20.0, 2.0);
  EXPECT_LT(fit->log_loss_after, fit->log_loss_before);
  EXPECT_EQ(fit->calls, 4000);
}

TEST(PosteriorTemperature, NeverSharperThanTheModel) {
  // Every call right: a smaller T would lower the loss further; it stays 1.
  auto fit = fitTemperature({5, 6, -4, -7}, {true, true, false, false});
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(fit->temperature, 1.0);
  EXPECT_EQ(fit->log_loss_after, fit->log_loss_before);
  // Calls no better than chance: a very large T, every probability near 0.5.
  auto chance = fitTemperature({5, -5, 5, -5}, {true, true, false, false});
  ASSERT_TRUE(chance.ok());
  EXPECT_GT(chance->temperature, 1e3);
}

TEST(PosteriorTemperature, BadInputSaysWhatIsWrong) {
  EXPECT_FALSE(fitTemperature({1, 2, 3}, {true, false}).ok());
  auto one_class = fitTemperature({1, 2, 3, 4}, {true, true, true, true});
  ASSERT_FALSE(one_class.ok());
  EXPECT_NE(one_class.error().message.find("both classes"), std::string::npos);
  EXPECT_FALSE(fitTemperature({1, -2}, {true, false}).ok());
  EXPECT_FALSE(fitTemperature({1, -2, NAN, 4}, {true, false, true, false}).ok());
}
