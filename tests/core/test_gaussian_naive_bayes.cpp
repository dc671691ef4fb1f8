// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/gaussian_naive_bayes.h"

#include <cmath>

#include <gtest/gtest.h>

using phenoarm::core::fitGaussianNaiveBayes;

TEST(GaussianNaiveBayes, MeansVariancesAndPriorsByHand) {
  // Class 0: x = {0, 2} -> mean 1, population variance 1; class 1: {4, 6, 8} -> mean 6,
  // variance 8/3. Overall variance of {0,2,4,6,8} = 8, so epsilon = 1e-9 * 8.
  auto m = fitGaussianNaiveBayes({{0}, {2}, {4}, {6}, {8}}, {0, 0, 1, 1, 1}, {"a", "b"}, {"f"});
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_DOUBLE_EQ(m->mean[0][0], 1.0);
  EXPECT_DOUBLE_EQ(m->mean[1][0], 6.0);
  EXPECT_NEAR(m->epsilon, 8e-9, 1e-20);
  EXPECT_NEAR(m->variance[0][0], 1.0 + 8e-9, 1e-15);
  EXPECT_NEAR(m->variance[1][0], 8.0 / 3.0 + 8e-9, 1e-15);
  EXPECT_DOUBLE_EQ(m->prior[0], 0.4);
  EXPECT_DOUBLE_EQ(m->prior[1], 0.6);
}

TEST(GaussianNaiveBayes, PosteriorIsBayesRuleNormalised) {
  auto m = fitGaussianNaiveBayes({{0}, {2}, {4}, {6}, {8}}, {0, 0, 1, 1, 1}, {"a", "b"}, {"f"});
  ASSERT_TRUE(m.ok());
  const double x = 3.0;
  // By hand: prior * N(x; mean, var), normalised over the two classes.
  auto normal = [](double v, double mu, double var) {
    return std::exp(-(v - mu) * (v - mu) / (2 * var)) / std::sqrt(2 * M_PI * var);
  };
  const double a = 0.4 * normal(x, 1, m->variance[0][0]);
  const double b = 0.6 * normal(x, 6, m->variance[1][0]);
  const auto p = m->posterior({x});
  EXPECT_NEAR(p[0], a / (a + b), 1e-12);
  EXPECT_NEAR(p[0] + p[1], 1.0, 1e-12);
  EXPECT_EQ(m->predict({x}), a > b ? 0 : 1);
}

// Leaving features out integrates them out: the posterior from column 1 alone is that of the
// model trained on column 1 alone (up to the smoothing, which depends on all columns).
TEST(GaussianNaiveBayes, SomeColumnsGiveTheModelOfThoseColumns) {
  const std::vector<std::vector<double>> x{{0, 3}, {2, 1}, {1, 2}, {4, 6}, {6, 9}, {8, 5}};
  const std::vector<int> y{0, 0, 0, 1, 1, 1};
  auto both = fitGaussianNaiveBayes(x, y, {"a", "b"}, {"f", "g"});
  std::vector<std::vector<double>> g_only;
  for (const auto& row : x) g_only.push_back({row[1]});
  auto one = fitGaussianNaiveBayes(g_only, y, {"a", "b"}, {"g"});
  ASSERT_TRUE(both.ok() && one.ok());
  for (double g : {0.0, 3.5, 5.0, 12.0}) {
    const auto sub = both->logPosteriorOver({1}, {g});
    const auto ref = one->logPosterior({g});
    EXPECT_NEAR(sub[0], ref[0], 1e-6) << g;
    EXPECT_NEAR(sub[1], ref[1], 1e-6) << g;
    // ... and differs from the posterior of both columns with f at either class mean.
    EXPECT_GT(std::abs(both->logPosterior({1.0, g})[0] - sub[0]), 1e-3) << g;
  }
  EXPECT_EQ(both->logPosteriorOver({0, 1}, {3.0, 4.0}), both->logPosterior({3.0, 4.0}));
  EXPECT_THROW(both->logPosteriorOver({2}, {1.0}), std::invalid_argument);
  EXPECT_THROW(both->logPosteriorOver({0, 1}, {1.0}), std::invalid_argument);
}

TEST(GaussianNaiveBayes, FarPointsStayFinite) {
  // Without log-sum-exp both joint likelihoods underflow to 0 and 0/0 is NaN.
  auto m = fitGaussianNaiveBayes({{0}, {1}, {10}, {11}}, {0, 0, 1, 1}, {"a", "b"}, {"f"});
  ASSERT_TRUE(m.ok());
  const auto p = m->posterior({1e6});
  EXPECT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]));
  EXPECT_NEAR(p[1], 1.0, 1e-12);
}

TEST(GaussianNaiveBayes, ConstantFeatureIsSmoothed) {
  // Feature 1 is constant in every class: its variance is epsilon, not 0 (no division by 0).
  auto m = fitGaussianNaiveBayes({{0, 5}, {1, 5}, {10, 5}, {11, 5}}, {0, 0, 1, 1}, {"a", "b"},
                                 {"f", "g"});
  ASSERT_TRUE(m.ok());
  EXPECT_GT(m->variance[0][1], 0.0);
  EXPECT_EQ(m->predict({0.5, 5}), 0);
}

TEST(GaussianNaiveBayes, RejectsBadTrainingData) {
  EXPECT_FALSE(
      fitGaussianNaiveBayes({{0}, {1}, {2}}, {0, 0, 1}, {"a", "b"}, {"f"}).ok());  // 1 sample
  EXPECT_FALSE(fitGaussianNaiveBayes({{0}, {1}}, {0}, {"a", "b"}, {"f"}).ok());    // sizes
  EXPECT_FALSE(fitGaussianNaiveBayes({{0}, {1}, {2}, {NAN}}, {0, 0, 1, 1}, {"a", "b"}, {"f"}).ok());
  EXPECT_FALSE(fitGaussianNaiveBayes({{0}, {1}, {2}, {3}}, {0, 0, 1, 2}, {"a", "b"}, {"f"}).ok());
  auto r = fitGaussianNaiveBayes({{0}, {1}, {2}}, {0, 0, 1}, {"a", "b"}, {"f"});
  EXPECT_NE(r.error().message.find("at least 2"), std::string::npos);
}
