// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "core/diagnosis.h"
#include "core/result.h"

namespace phenoarm::core {

/// One labelled training image's texture (its windows' feature vectors).
struct LabelledLeaf {
  std::string name;
  /// Images of one plant stay in one fold: leaves of a plant, and one leaf on several days,
  /// look alike, so splitting them would let the classifier see the test plant. Empty: the
  /// image is its own group.
  std::string plant;
  int label = 0;
  std::vector<std::vector<double>> features;  ///< [window][feature]
};

/// Accuracy of models trained without each fold on that fold.
struct DiagnosisCrossValidation {
  int folds = 0;
  long images = 0, images_correct = 0;
  /// Per image, against the positive class: true/false positives and negatives.
  long true_positive = 0, false_negative = 0, false_positive = 0, true_negative = 0;
  /// Per plant (images that name their plant only), core::diagnosePlant's default rule.
  long plants = 0, plants_correct = 0;
  /// Every held-out call's log-odds of the positive class (positiveLogOdds, by models of
  /// temperature 1) and its truth, for fitTemperature: per plant when the images name their
  /// plants (the call that is reported), else per image.
  std::vector<double> log_odds;
  std::vector<bool> truth_positive;
};

/// Grouped, stratified k-fold cross-validation: the groups (plants, else single images) are
/// ordered by class, then by first appearance, and dealt to the folds in turn, so each fold
/// holds a share of each class. With fewer groups than `folds` it becomes leave-one-group-out.
/// Each fold's model is core::trainDiagnosis on the other folds' windows with `params`; a held
/// out image is called by its windows combined with params.combine_windows (as
/// diagnoseLeaf). Fails with InvalidInput for folds < 2, fewer than 2 groups, or a fold
/// whose training part lacks a class (too few images: use fewer folds).
Result<DiagnosisCrossValidation> crossValidateDiagnosis(
    const std::vector<LabelledLeaf>& leaves, const std::vector<std::string>& classes,
    const std::vector<std::string>& feature_names, const DiagnosisParams& params,
    const std::string& positive_class, int folds);

}  // namespace phenoarm::core
