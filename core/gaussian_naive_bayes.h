// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "core/result.h"

namespace phenoarm::core {

/// Training settings.
struct GaussianNaiveBayesParams {
  /// Added to every variance: this times the largest per-feature variance of the whole
  /// training set, scikit-learn's var_smoothing (same default), so that a feature that is
  /// constant within a class does not give a zero variance and infinite log-likelihoods.
  double var_smoothing = 1e-9;
  /// Class priors from the training counts (false: equal priors, for a training set whose
  /// class balance says nothing about the field).
  bool priors_from_counts = true;
};

/// A Gaussian naive Bayes classifier: each feature independent and normal within a class.
/// Our own implementation, following scikit-learn's GaussianNB (population variances, the
/// same smoothing), so the numbers can be checked by hand.
struct GaussianNaiveBayes {
  std::vector<std::string> classes;           ///< class names, index = class id
  std::vector<std::string> feature_names;     ///< one per feature column
  std::vector<double> prior;                  ///< P(class), sums to 1
  std::vector<long> class_count;              ///< training samples per class
  std::vector<std::vector<double>> mean;      ///< [class][feature]
  std::vector<std::vector<double>> variance;  ///< [class][feature], smoothing included
  double epsilon = 0;                         ///< the smoothing that was added

  /// Normalised log posteriors log P(class | x) (log-sum-exp, so they stay finite however
  /// far x lies from every class). `x` must have feature_names.size() values (a bug otherwise:
  /// std::invalid_argument).
  std::vector<double> logPosterior(const std::vector<double>& x) const;
  /// The same from some features only: `values[k]` is feature `columns[k]`. Naive Bayes
  /// with the other features unobserved is this, they integrate out (an image where some
  /// features cannot be computed still gets a posterior from the rest). A column out of
  /// range or sizes that disagree are a bug (std::invalid_argument).
  std::vector<double> logPosteriorOver(const std::vector<std::size_t>& columns,
                                       const std::vector<double>& values) const;
  /// exp(logPosterior(x)): sums to 1.
  std::vector<double> posterior(const std::vector<double>& x) const;
  /// The class of largest posterior.
  int predict(const std::vector<double>& x) const;
};

/// Fits the classifier to rows `x` (one per sample, all with feature_names.size() values)
/// and labels `y` (0..classes.size()-1). Fails with InvalidInput when sizes disagree, a value
/// is not finite, a label is out of range, or a class has fewer than 2 samples (no variance).
Result<GaussianNaiveBayes> fitGaussianNaiveBayes(const std::vector<std::vector<double>>& x,
                                                 const std::vector<int>& y,
                                                 const std::vector<std::string>& classes,
                                                 const std::vector<std::string>& feature_names,
                                                 const GaussianNaiveBayesParams& params = {});

}  // namespace phenoarm::core
