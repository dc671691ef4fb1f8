// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/posterior_temperature.h"

#include <algorithm>
#include <cmath>

namespace phenoarm::core {
namespace {

constexpr double kFloor = 1e-300;

// -log sigmoid(s), without overflow for large |s|.
double logLoss(double s) {
  return s > 0 ? std::log1p(std::exp(-s)) : -s + std::log1p(std::exp(s));
}

// The mean log loss with the log-odds scaled by w = 1 / T (the search runs over w).
double meanLoss(const std::vector<double>& z, const std::vector<bool>& y, double w) {
  double sum = 0;
  for (std::size_t i = 0; i < z.size(); ++i) sum += logLoss((y[i] ? 1.0 : -1.0) * w * z[i]);
  return sum / static_cast<double>(z.size());
}

}  // namespace

double meanLogLoss(const std::vector<double>& log_odds, const std::vector<bool>& positive,
                   double temperature) {
  return meanLoss(log_odds, positive, 1.0 / temperature);
}

std::vector<double> applyTemperature(const std::vector<double>& posterior, double temperature) {
  if (posterior.empty() || temperature == 1.0) return posterior;
  std::vector<double> out(posterior.size());
  for (std::size_t k = 0; k < posterior.size(); ++k)
    out[k] = std::log(std::max(posterior[k], kFloor)) / temperature;
  const double top = *std::max_element(out.begin(), out.end());
  double sum = 0;
  for (double& v : out) sum += v = std::exp(v - top);
  for (double& v : out) v /= sum;
  return out;
}

double positiveLogOdds(const std::vector<double>& posterior, std::size_t positive) {
  double other = 0;
  for (std::size_t k = 0; k < posterior.size(); ++k)
    if (k != positive) other += posterior[k];
  return std::log(std::max(posterior[positive], kFloor)) - std::log(std::max(other, kFloor));
}

Result<TemperatureFit> fitTemperature(const std::vector<double>& log_odds,
                                      const std::vector<bool>& positive) {
  if (log_odds.size() != positive.size()) {
    return makeError(ErrorCode::InvalidInput,
                     "fitTemperature: log_odds and positive differ in size.");
  }
  const long n = static_cast<long>(log_odds.size());
  const long pos = std::count(positive.begin(), positive.end(), true);
  if (n < 4 || pos == 0 || pos == n) {
    return makeError(ErrorCode::InvalidInput,
                     "A temperature needs at least 4 held-out calls of both classes (got " +
                         std::to_string(pos) + " positive of " + std::to_string(n) + ").");
  }
  for (double z : log_odds) {
    if (!std::isfinite(z))
      return makeError(ErrorCode::InvalidInput, "fitTemperature: a log-odds is not finite.");
  }
  // Golden-section search for w = 1 / T in [0, 1]: the loss is convex in w.
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 0.0, b = 1.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = meanLoss(log_odds, positive, c), fd = meanLoss(log_odds, positive, d);
  for (int it = 0; it < 100 && b - a > 1e-9; ++it) {
    if (fc <= fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = meanLoss(log_odds, positive, c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = meanLoss(log_odds, positive, d);
    }
  }
  double w = (a + b) / 2.0;
  // The end of the bracket when the loss still falls there (every call right: w = 1).
  if (meanLoss(log_odds, positive, 1.0) <= meanLoss(log_odds, positive, w)) w = 1.0;
  TemperatureFit fit;
  fit.temperature = 1.0 / std::max(w, 1e-6);  // calls no better than chance: all near 0.5
  fit.log_loss_before = meanLoss(log_odds, positive, 1.0);
  fit.log_loss_after = meanLoss(log_odds, positive, w);
  fit.calls = n;
  return fit;
}

}  // namespace phenoarm::core
