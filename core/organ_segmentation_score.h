// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace phenoarm::core {

/// How well a stem/leaf segmentation matches a truth organ partition, point by point.
/// Only points whose truth label is stem or leaf are scored; a plant point the segmentation
/// left as background counts as wrong in every accuracy.
struct OrganSegmentationScore {
  std::size_t points = 0;    ///< truth plant points scored
  int truth_leaves = 0;      ///< distinct truth leaf labels among them
  int predicted_leaves = 0;  ///< distinct predicted leaf labels on them
  bool leaf_count_exact = false;
  /// Fraction of points whose class (stem or leaf) is right.
  double stem_leaf_accuracy = 0;
  /// Fraction of points in the right organ: stem for stem, or the predicted leaf that the
  /// best one-to-one matching (largest total overlap) assigned to the point's truth leaf.
  double organ_accuracy = 0;
  double unlabelled_fraction = 0;  ///< plant points predicted as background
  /// Truth leaves whose matched predicted leaf overlaps them with intersection over union
  /// of at least 0.5 (a leaf found whole, neither split nor merged with another).
  int leaves_recovered = 0;
  double stem_recall = 0;  ///< truth stem points predicted stem
  double stem_precision =
      0;  ///< predicted stem points (among scored) that are truth stem; 0 if none
};

/// Scores `predicted` against `truth`, both per point in the same order, labelled as in
/// core/types.h (kLabelStem, leafLabel(k), kLabelBackground); the numbering of leaves need
/// not agree. Sizes must match (a bug otherwise: throws std::invalid_argument).
OrganSegmentationScore scoreOrganSegmentation(const std::vector<std::uint32_t>& truth,
                                              const std::vector<std::uint32_t>& predicted);

}  // namespace phenoarm::core
