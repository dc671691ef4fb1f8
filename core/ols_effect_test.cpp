// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/ols_effect_test.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Dense>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace phenoarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A pivot below this fraction of the largest one (columns scaled to unit length) means the
// columns are dependent to working precision.
constexpr double kRankThreshold = 1e-10;

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

double twoSidedT(double t, int df) {
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;  // an exact fit
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::fabs(t)));
}

double upperF(double f, int df1, int df2) {
  if (std::isnan(f)) return kNaN;
  if (std::isinf(f)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f(df1, df2), f));
}

}  // namespace

Result<OlsFit> fitOls(const std::vector<double>& y, const std::vector<Regressor>& regressors,
                      const OlsParams& params) {
  const std::size_t n = y.size();
  const std::size_t p = regressors.size() + 1;
  if (!(params.confidence > 0.0 && params.confidence < 1.0)) {
    return makeError(ErrorCode::InvalidInput,
                     "OLS: the confidence level must lie strictly between 0 and 1, not " +
                         num(params.confidence));
  }
  if (n < p + 1) {
    return makeError(ErrorCode::InvalidInput,
                     "OLS: " + std::to_string(n) + " observations for " + std::to_string(p) +
                         " parameters; at least " + std::to_string(p + 1) +
                         " are needed to leave a residual degree of freedom (measure "
                         "more plants or days)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) {
      return makeError(ErrorCode::InvalidInput,
                       "OLS: response value " + std::to_string(i + 1) + " is not finite");
    }
  }
  Eigen::MatrixXd x(n, p);
  x.col(0).setOnes();
  for (std::size_t j = 0; j < regressors.size(); ++j) {
    const Regressor& r = regressors[j];
    if (r.values.size() != n) {
      return makeError(ErrorCode::InvalidInput,
                       "OLS: regressor '" + r.name + "' has " + std::to_string(r.values.size()) +
                           " values for " + std::to_string(n) + " observations");
    }
    bool constant = true;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(r.values[i])) {
        return makeError(ErrorCode::InvalidInput, "OLS: regressor '" + r.name + "' value " +
                                                      std::to_string(i + 1) + " is not finite");
      }
      constant = constant && r.values[i] == r.values[0];
      x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j + 1)) = r.values[i];
    }
    if (constant) {
      return makeError(ErrorCode::InvalidInput,
                       "OLS: regressor '" + r.name + "' is " + num(r.values[0]) +
                           " for every one of the " + std::to_string(n) +
                           " observations, so its effect cannot be told apart from "
                           "the intercept; leave it out or add observations where it "
                           "differs");
    }
  }
  const Eigen::Map<const Eigen::VectorXd> yv(y.data(), static_cast<Eigen::Index>(n));

  // Unit-length columns make the rank threshold independent of the regressors' units.
  const Eigen::VectorXd scale = x.colwise().norm().transpose();
  const Eigen::MatrixXd xs = x * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(xs);
  qr.setThreshold(kRankThreshold);
  if (qr.rank() < static_cast<Eigen::Index>(p)) {
    return makeError(ErrorCode::InvalidInput,
                     "OLS: the regressors are linearly dependent (rank " +
                         std::to_string(qr.rank()) + " of " + std::to_string(p) +
                         " columns with the intercept), so their effects cannot be "
                         "separated (e.g. every infected plant sampled on other days than "
                         "the healthy ones); collect a balanced design or drop a regressor");
  }
  const Eigen::VectorXd b = qr.solve(yv).cwiseQuotient(scale);
  const Eigen::VectorXd fitted = x * b;
  const Eigen::VectorXd resid = yv - fitted;

  // (X'X)^-1 = D^-1 P R^-1 R^-T P^T D^-1 from X D^-1 P = Q R.
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inv = r.triangularView<Eigen::Upper>().solve(
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p)));
  const Eigen::MatrixXd unscaled =
      qr.colsPermutation() * (r_inv * r_inv.transpose()) * qr.colsPermutation().transpose();
  const Eigen::MatrixXd xtx_inv =
      scale.cwiseInverse().asDiagonal() * unscaled * scale.cwiseInverse().asDiagonal();

  OlsFit fit;
  fit.observations = n;
  fit.df_model = static_cast<int>(p) - 1;
  fit.df_resid = static_cast<int>(n - p);
  fit.ssr = resid.squaredNorm();
  const double mse = fit.ssr / fit.df_resid;
  fit.rmse = std::sqrt(mse);
  const double tss = (yv.array() - yv.mean()).square().sum();
  fit.r_squared = tss > 0 ? 1.0 - fit.ssr / tss : kNaN;
  fit.adj_r_squared = 1.0 - static_cast<double>(n - 1) / fit.df_resid * (1.0 - fit.r_squared);
  // Rounding can leave ssr a hair above tss when y is (nearly) constant: F is never negative.
  const double explained = std::max(0.0, tss - fit.ssr);
  fit.f = fit.df_model > 0 ? (explained / fit.df_model) / mse : kNaN;
  fit.f_p = fit.df_model > 0 ? upperF(fit.f, fit.df_model, fit.df_resid) : kNaN;

  const boost::math::students_t t_dist(fit.df_resid);
  const double t_crit =
      boost::math::quantile(boost::math::complement(t_dist, (1.0 - params.confidence) / 2.0));
  for (std::size_t j = 0; j < p; ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    OlsCoefficient c;
    c.name = j == 0 ? "Intercept" : regressors[j - 1].name;
    c.estimate = b(k);
    c.std_error = std::sqrt(mse * xtx_inv(k, k));
    c.t = c.estimate / c.std_error;
    c.p = twoSidedT(c.t, fit.df_resid);
    c.ci_low = c.estimate - t_crit * c.std_error;
    c.ci_high = c.estimate + t_crit * c.std_error;
    if (j > 0) {
      // Dropping one column raises the SSR by b_j^2 / [(X'X)^-1]_jj = t_j^2 * mse.
      OlsEffectTest e;
      e.name = c.name;
      e.f = c.t * c.t;
      e.sum_sq = c.estimate * c.estimate / xtx_inv(k, k);
      e.p = upperF(e.f, 1, fit.df_resid);
      fit.effects.push_back(e);
    }
    fit.coefficients.push_back(std::move(c));
  }
  fit.fitted.assign(fitted.data(), fitted.data() + n);
  fit.residuals.assign(resid.data(), resid.data() + n);
  return fit;
}

Result<OlsFit> testInfectionEffect(const std::vector<EffectObservation>& observations,
                                   const OlsParams& params) {
  std::vector<double> y;
  Regressor days{"days", {}}, infected{"infected", {}};
  std::size_t infected_count = 0;
  for (const auto& o : observations) {
    if (!(o.trait > 0.0) || !std::isfinite(o.trait)) {
      return makeError(ErrorCode::InvalidInput,
                       "effect test: " + o.label + " has trait value " + num(o.trait) +
                           "; log(trait) needs a positive finite value (remove or "
                           "re-measure that observation)");
    }
    y.push_back(std::log(o.trait));
    days.values.push_back(o.days);
    infected.values.push_back(o.infected ? 1.0 : 0.0);
    infected_count += o.infected;
  }
  const std::size_t n = observations.size();
  if (n >= 4) {  // fitOls reports too few observations first
    if (infected_count == 0 || infected_count == n) {
      return makeError(
          ErrorCode::InvalidInput,
          std::string("effect test: all ") + std::to_string(n) + " observations are " +
              (infected_count == 0 ? "healthy" : "infected") +
              ", so the infected effect cannot be estimated; it needs both infected and healthy "
              "plants (check the labels or the diagnosis)");
    }
    bool one_day = true;
    for (const auto& o : observations) one_day = one_day && o.days == observations.front().days;
    if (one_day) {
      return makeError(ErrorCode::InvalidInput,
                       "effect test: all " + std::to_string(n) +
                           " observations are from the same sampling day, so the "
                           "days effect cannot be estimated; it needs sessions from "
                           "at least two days");
    }
  }
  return fitOls(y, {days, infected}, params);
}

}  // namespace phenoarm::core
