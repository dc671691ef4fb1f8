// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/organ_segmentation_score.h"

#include <map>
#include <stdexcept>

#include "core/hungarian_assignment.h"
#include "core/types.h"

namespace phenoarm::core {

OrganSegmentationScore scoreOrganSegmentation(const std::vector<std::uint32_t>& truth,
                                              const std::vector<std::uint32_t>& predicted) {
  if (truth.size() != predicted.size())
    throw std::invalid_argument("scoreOrganSegmentation: sizes differ");
  OrganSegmentationScore s;
  std::map<std::uint32_t, int> truth_leaf, pred_leaf;  // label -> dense index
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] != kLabelStem && !isLeafLabel(truth[i])) continue;
    if (isLeafLabel(truth[i])) truth_leaf.emplace(truth[i], static_cast<int>(truth_leaf.size()));
    if (isLeafLabel(predicted[i]))
      pred_leaf.emplace(predicted[i], static_cast<int>(pred_leaf.size()));
  }
  s.truth_leaves = static_cast<int>(truth_leaf.size());
  s.predicted_leaves = static_cast<int>(pred_leaf.size());
  s.leaf_count_exact = s.truth_leaves == s.predicted_leaves;

  std::vector<std::vector<double>> overlap(truth_leaf.size(),
                                           std::vector<double>(pred_leaf.size(), 0));
  std::vector<double> truth_size(truth_leaf.size(), 0), pred_size(pred_leaf.size(), 0);
  std::size_t class_right = 0, stem_right = 0, unlabelled = 0, truth_stem = 0, pred_stem = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::uint32_t t = truth[i], p = predicted[i];
    if (t != kLabelStem && !isLeafLabel(t)) continue;
    ++s.points;
    unlabelled += p != kLabelStem && !isLeafLabel(p);
    class_right += (t == kLabelStem && p == kLabelStem) || (isLeafLabel(t) && isLeafLabel(p));
    truth_stem += t == kLabelStem;
    pred_stem += p == kLabelStem;
    stem_right += t == kLabelStem && p == kLabelStem;
    if (isLeafLabel(p)) pred_size[static_cast<std::size_t>(pred_leaf.at(p))] += 1;
    if (!isLeafLabel(t)) continue;
    const auto ti = static_cast<std::size_t>(truth_leaf.at(t));
    truth_size[ti] += 1;
    if (isLeafLabel(p)) overlap[ti][static_cast<std::size_t>(pred_leaf.at(p))] += 1;
  }
  if (s.points == 0) return s;
  const std::vector<int> match = maxWeightAssignment(overlap);
  double leaf_right = 0;
  for (std::size_t ti = 0; ti < match.size(); ++ti) {
    if (match[ti] < 0) continue;
    const auto pj = static_cast<std::size_t>(match[ti]);
    const double inter = overlap[ti][pj];
    leaf_right += inter;
    if (inter > 0 && inter / (truth_size[ti] + pred_size[pj] - inter) >= 0.5) ++s.leaves_recovered;
  }
  const auto n = static_cast<double>(s.points);
  s.stem_leaf_accuracy = static_cast<double>(class_right) / n;
  s.organ_accuracy = (static_cast<double>(stem_right) + leaf_right) / n;
  s.unlabelled_fraction = static_cast<double>(unlabelled) / n;
  s.stem_recall =
      truth_stem ? static_cast<double>(stem_right) / static_cast<double>(truth_stem) : 0;
  s.stem_precision =
      pred_stem ? static_cast<double>(stem_right) / static_cast<double>(pred_stem) : 0;
  return s;
}

}  // namespace phenoarm::core
