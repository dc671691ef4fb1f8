// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnosis_cross_validation.h"

#include <algorithm>
#include <map>

#include "core/posterior_temperature.h"

namespace phenoarm::core {

Result<DiagnosisCrossValidation> crossValidateDiagnosis(
    const std::vector<LabelledLeaf>& leaves, const std::vector<std::string>& classes,
    const std::vector<std::string>& feature_names, const DiagnosisParams& params,
    const std::string& positive_class, int folds) {
  if (folds < 2) {
    return makeError(ErrorCode::InvalidInput, "Cross-validation needs at least 2 folds.");
  }
  // Groups in order of first appearance, each with its class (the first image's).
  std::vector<std::string> group_keys;
  std::map<std::string, int> group_label;
  for (const auto& l : leaves) {
    const std::string key = l.plant.empty() ? "image:" + l.name : "plant:" + l.plant;
    if (group_label.emplace(key, l.label).second) group_keys.push_back(key);
  }
  if (group_keys.size() < 2) {
    return makeError(ErrorCode::InvalidInput,
                     "Cross-validation needs images of at least 2 plants.");
  }
  std::stable_sort(group_keys.begin(), group_keys.end(),
                   [&](const auto& a, const auto& b) { return group_label[a] < group_label[b]; });
  const int k = std::min<int>(folds, static_cast<int>(group_keys.size()));
  std::map<std::string, int> fold_of;
  for (std::size_t i = 0; i < group_keys.size(); ++i)
    fold_of[group_keys[i]] = static_cast<int>(i) % k;
  auto foldOf = [&](const LabelledLeaf& l) {
    return fold_of[l.plant.empty() ? "image:" + l.name : "plant:" + l.plant];
  };
  const auto pos_it = std::find(classes.begin(), classes.end(), positive_class);
  const int positive = static_cast<int>(pos_it - classes.begin());

  DiagnosisCrossValidation out;
  out.folds = k;
  std::vector<double> image_log_odds;
  std::vector<bool> image_truth;
  for (int f = 0; f < k; ++f) {
    TrainingSet train;
    train.classes = classes;
    train.feature_names = feature_names;
    for (const auto& l : leaves) {
      if (foldOf(l) == f) continue;
      for (const auto& x : l.features) {
        train.x.push_back(x);
        train.y.push_back(l.label);
      }
      ++train.images;
    }
    auto model = trainDiagnosis(train, params, positive_class);
    if (!model) {
      return makeError(ErrorCode::InvalidInput, "Cross-validation fold " + std::to_string(f + 1) +
                                                    " of " + std::to_string(k) +
                                                    " cannot be trained (" + model.error().message +
                                                    "); add images or use fewer --folds.");
    }
    std::map<std::string, std::vector<LeafDiagnosis>> by_plant;
    std::map<std::string, int> plant_label;
    for (const auto& l : leaves) {
      if (foldOf(l) != f) continue;
      LeafDiagnosis d;
      for (const auto& x : l.features)
        d.window_posteriors.push_back(model->classifier.posterior(x));
      auto combined = combinePosteriors(d.window_posteriors, params.combine_windows);
      if (!combined) return combined.error();
      d.posterior = std::move(combined.value());
      d.p_positive = d.posterior[static_cast<std::size_t>(positive)];
      d.positive = d.p_positive > 0.5;
      const bool truth = l.label == positive;
      ++out.images;
      out.images_correct += d.positive == truth;
      image_log_odds.push_back(positiveLogOdds(d.posterior, static_cast<std::size_t>(positive)));
      image_truth.push_back(truth);
      (truth ? (d.positive ? out.true_positive : out.false_negative)
             : (d.positive ? out.false_positive : out.true_negative))++;
      if (!l.plant.empty()) {
        by_plant[l.plant].push_back(std::move(d));
        plant_label[l.plant] = l.label;
      }
    }
    for (const auto& [plant, plant_leaves] : by_plant) {
      auto call = diagnosePlant(*model, plant_leaves);
      if (!call) return call.error();
      ++out.plants;
      out.plants_correct += call->positive == (plant_label[plant] == positive);
      out.log_odds.push_back(positiveLogOdds(call->posterior, static_cast<std::size_t>(positive)));
      out.truth_positive.push_back(plant_label[plant] == positive);
    }
  }
  if (out.plants == 0) {
    out.log_odds = std::move(image_log_odds);
    out.truth_positive = std::move(image_truth);
  }
  return out;
}

}  // namespace phenoarm::core
