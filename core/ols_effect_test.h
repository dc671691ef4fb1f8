// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/result.h"

namespace phenoarm::core {

/// One named column of the design matrix (the intercept is added by the fit).
struct Regressor {
  std::string name;
  std::vector<double> values;  ///< one per observation
};

/// Fit settings.
struct OlsParams {
  double confidence = 0.95;  ///< level of the coefficients' confidence intervals, in (0, 1)
};

/// One coefficient row, as statsmodels' OLS summary prints it.
struct OlsCoefficient {
  std::string name;  ///< "Intercept" or the regressor's name
  double estimate = 0;
  double std_error = 0;  ///< sqrt of the diagonal of s^2 (X'X)^-1, s^2 the residual mean square
  double t = 0;          ///< estimate / std_error
  double p = 0;          ///< two-sided, Student t with df_resid degrees of freedom
  double ci_low = 0, ci_high = 0;  ///< estimate -/+ t quantile * std_error at OlsParams::confidence
};

/// The F test of one effect (regressor): the rise in the residual sum of squares when it is
/// dropped from the model, over the residual mean square. For single-column effects without
/// interactions this is statsmodels' `anova_lm(model, typ=2)` row, and F = t^2.
struct OlsEffectTest {
  std::string name;
  double sum_sq = 0;  ///< extra sum of squares of the effect = t^2 * residual mean square
  int df = 1;         ///< numerator degrees of freedom (1: one column per effect)
  double f = 0;
  double p = 0;  ///< upper tail of Fisher F(df, df_resid)
};

/// An ordinary least squares fit of y on an intercept and the regressors.
struct OlsFit {
  std::vector<OlsCoefficient> coefficients;  ///< intercept first, then the regressors in order
  std::vector<OlsEffectTest> effects;        ///< one per regressor, in order (no intercept)
  std::size_t observations = 0;
  int df_model = 0;          ///< number of regressors (parameters - 1)
  int df_resid = 0;          ///< observations - parameters
  double ssr = 0;            ///< residual sum of squares
  double r_squared = 0;      ///< 1 - ssr / centred total sum of squares (NaN when y is constant)
  double adj_r_squared = 0;  ///< 1 - (n - 1) / df_resid * (1 - R^2)
  /// Root mean square error sqrt(ssr / df_resid): the residual standard error (statsmodels'
  /// sqrt(mse_resid)), not the biased sqrt(ssr / n). In the unit of y.
  double rmse = 0;
  double f = 0;                   ///< overall F: (explained SS / df_model) / (ssr / df_resid)
  double f_p = 0;                 ///< its upper-tail p-value from F(df_model, df_resid)
  std::vector<double> fitted;     ///< X b, one per observation
  std::vector<double> residuals;  ///< y - X b
};

/// Least squares of y on [1, regressors...] by a column-pivoting Householder QR of the design
/// (never the normal equations, which square the condition number). p-values and intervals use
/// Boost.Math's Student t and Fisher F distributions. Fails with InvalidInput, saying what to
/// do, when: sizes disagree; a value is not finite; there are fewer than parameters + 1
/// observations (no residual degree of freedom); a regressor is constant (its effect is not
/// separable from the intercept); the columns are otherwise linearly dependent; or the
/// confidence is outside (0, 1). With zero residuals (an exact fit) std errors are 0 and t
/// ratios infinite.
Result<OlsFit> fitOls(const std::vector<double>& y, const std::vector<Regressor>& regressors,
                      const OlsParams& params = {});

/// One measurement for the infection effect test.
struct EffectObservation {
  std::string label;  ///< names the observation in error messages, e.g. "session S3 leaf 2"
  double trait = 0;   ///< the trait value, > 0 (any unit: the log makes the effects unit-free)
  double days = 0;    ///< sampling day, counted from the first day
  bool infected = false;
};

/// The effect test of the thesis: y = log(trait) on an intercept, days and infected (0/1), so
/// exp(coefficient) is a multiplicative effect (infected: trait ratio infected/healthy at equal
/// day; days: growth factor per day). Coefficients come out as "Intercept", "days",
/// "infected". Fails as fitOls, and with a non-positive trait (log undefined, naming the
/// observation) or when every observation is healthy, or every one infected, or all were
/// sampled on the same day (the message says which effect cannot be estimated).
Result<OlsFit> testInfectionEffect(const std::vector<EffectObservation>& observations,
                                   const OlsParams& params = {});

}  // namespace phenoarm::core
