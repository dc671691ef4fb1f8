// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/gaussian_naive_bayes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace phenoarm::core {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)

}  // namespace

std::vector<double> GaussianNaiveBayes::logPosterior(const std::vector<double>& x) const {
  if (x.size() != feature_names.size()) {
    throw std::invalid_argument("GaussianNaiveBayes: feature vector of wrong length");
  }
  std::vector<std::size_t> all(x.size());
  for (std::size_t f = 0; f < all.size(); ++f) all[f] = f;
  return logPosteriorOver(all, x);
}

std::vector<double> GaussianNaiveBayes::logPosteriorOver(const std::vector<std::size_t>& columns,
                                                         const std::vector<double>& values) const {
  if (values.size() != columns.size()) {
    throw std::invalid_argument("GaussianNaiveBayes: as many values as columns needed");
  }
  for (std::size_t f : columns) {
    if (f >= feature_names.size())
      throw std::invalid_argument("GaussianNaiveBayes: no such column");
  }
  std::vector<double> joint(classes.size());
  for (std::size_t c = 0; c < classes.size(); ++c) {
    double l = std::log(prior[c]);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const std::size_t f = columns[k];
      const double d = values[k] - mean[c][f];
      l -= 0.5 * (kLog2Pi + std::log(variance[c][f]) + d * d / variance[c][f]);
    }
    joint[c] = l;
  }
  const double top = *std::max_element(joint.begin(), joint.end());
  double sum = 0.0;
  for (double l : joint) sum += std::exp(l - top);
  const double log_evidence = top + std::log(sum);
  for (double& l : joint) l -= log_evidence;
  return joint;
}

std::vector<double> GaussianNaiveBayes::posterior(const std::vector<double>& x) const {
  auto p = logPosterior(x);
  for (double& v : p) v = std::exp(v);
  return p;
}

int GaussianNaiveBayes::predict(const std::vector<double>& x) const {
  const auto l = logPosterior(x);
  return static_cast<int>(std::max_element(l.begin(), l.end()) - l.begin());
}

Result<GaussianNaiveBayes> fitGaussianNaiveBayes(const std::vector<std::vector<double>>& x,
                                                 const std::vector<int>& y,
                                                 const std::vector<std::string>& classes,
                                                 const std::vector<std::string>& feature_names,
                                                 const GaussianNaiveBayesParams& params) {
  const std::size_t nf = feature_names.size(), nc = classes.size();
  if (x.size() != y.size() || x.empty() || nc < 2 || nf == 0) {
    return makeError(ErrorCode::InvalidInput,
                     "Naive Bayes training needs as many labels as samples, at least one sample, "
                     "two classes and one feature.");
  }
  GaussianNaiveBayes m;
  m.classes = classes;
  m.feature_names = feature_names;
  m.class_count.assign(nc, 0);
  m.mean.assign(nc, std::vector<double>(nf, 0.0));
  m.variance.assign(nc, std::vector<double>(nf, 0.0));
  std::vector<double> all_mean(nf, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].size() != nf) {
      return makeError(ErrorCode::InvalidInput, "Naive Bayes training sample " + std::to_string(i) +
                                                    " has " + std::to_string(x[i].size()) +
                                                    " features, expected " + std::to_string(nf) +
                                                    ".");
    }
    if (y[i] < 0 || static_cast<std::size_t>(y[i]) >= nc) {
      return makeError(
          ErrorCode::InvalidInput,
          "Naive Bayes training label " + std::to_string(y[i]) + " is not a class index.");
    }
    for (std::size_t f = 0; f < nf; ++f) {
      if (!std::isfinite(x[i][f])) {
        return makeError(ErrorCode::InvalidInput, "Naive Bayes training sample " +
                                                      std::to_string(i) + " has a non-finite " +
                                                      feature_names[f] + ".");
      }
      m.mean[y[i]][f] += x[i][f];
      all_mean[f] += x[i][f];
    }
    ++m.class_count[y[i]];
  }
  for (std::size_t c = 0; c < nc; ++c) {
    if (m.class_count[c] < 2) {
      return makeError(ErrorCode::InvalidInput, "Class '" + classes[c] + "' has " +
                                                    std::to_string(m.class_count[c]) +
                                                    " training samples; give it at least 2.");
    }
    for (double& v : m.mean[c]) v /= static_cast<double>(m.class_count[c]);
  }
  for (double& v : all_mean) v /= static_cast<double>(x.size());
  std::vector<double> all_var(nf, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t f = 0; f < nf; ++f) {
      const double d = x[i][f] - m.mean[y[i]][f];
      m.variance[y[i]][f] += d * d;
      const double a = x[i][f] - all_mean[f];
      all_var[f] += a * a / static_cast<double>(x.size());
    }
  }
  m.epsilon = params.var_smoothing * *std::max_element(all_var.begin(), all_var.end());
  // A training set where every feature is constant still needs a positive variance.
  if (m.epsilon <= 0.0) m.epsilon = std::max(params.var_smoothing, 1e-300);
  for (std::size_t c = 0; c < nc; ++c) {
    for (double& v : m.variance[c]) v = v / static_cast<double>(m.class_count[c]) + m.epsilon;
  }
  m.prior.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    m.prior[c] = params.priors_from_counts
                     ? static_cast<double>(m.class_count[c]) / static_cast<double>(x.size())
                     : 1.0 / static_cast<double>(nc);
  }
  return m;
}

}  // namespace phenoarm::core
