// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "core/result.h"

namespace phenoarm::core {

/// Temperature scaling of a classifier's posteriors: p_k proportional to p_k^(1 / T). With
/// two classes it divides the log-odds by T, so the call (which class is above 0.5) never
/// changes, only how sure it is. Naive Bayes multiplies the likelihoods of correlated
/// texture columns as if independent and gives posteriors like 1e-30 where it is right 95 %
/// of the time; a temperature fitted on held-out calls makes "0.8" mean about 80 %.
///
/// Returns `posterior` tempered by `temperature` (> 0; 1 leaves it as it is), computed on the
/// logs so that tiny probabilities (floored at 1e-300) stay ordered; the result sums to 1.
std::vector<double> applyTemperature(const std::vector<double>& posterior, double temperature);

/// The fitted temperature and what it did on the calls it was fitted to.
struct TemperatureFit {
  double temperature = 1.0;
  double log_loss_before = 0;  ///< mean -log p(true class), temperature 1
  double log_loss_after = 0;   ///< the same with `temperature`
  long calls = 0;
};

/// Fits T >= 1 minimising the mean log loss of sigmoid(log_odds / T) against `positive`
/// (one held-out call each: log p(positive) - log p(negative), and whether it was). The loss
/// is convex in 1 / T, so a bracketing search finds the minimum. T is kept >= 1 (never
/// sharper than the model): when every call is right the loss keeps falling as T shrinks,
/// which says nothing about the next plant. Fails with InvalidInput for sizes that differ,
/// fewer than 4 calls, a class missing, or a log-odds that is not finite.
Result<TemperatureFit> fitTemperature(const std::vector<double>& log_odds,
                                      const std::vector<bool>& positive);

/// Mean -log p(true class) of the calls sigmoid(log_odds / temperature) against `positive`
/// (same sizes, not empty), without overflow for any log-odds.
double meanLogLoss(const std::vector<double>& log_odds, const std::vector<bool>& positive,
                   double temperature);

/// log p(positive) - log p(other) of a two-class posterior, probabilities floored at 1e-300.
double positiveLogOdds(const std::vector<double>& posterior, std::size_t positive);

}  // namespace phenoarm::core
