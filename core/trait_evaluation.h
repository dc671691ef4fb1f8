// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/plant_traits.h"
#include "core/truth.h"

namespace phenoarm::core {

/// How measured leaves are paired with truth leaves.
struct LeafMatchParams {
  /// A measured leaf matches a truth leaf when their skeleton centres are closer than this
  /// (metres) and its base lies within `max_base_distance_m`; pairs are made nearest first.
  double max_center_distance_m = 0.06;
  double max_base_distance_m = 0.08;
};

/// One measured leaf paired with its truth leaf.
struct LeafMatch {
  int truth_index = 0;
  int measured_index = 0;
  std::optional<double> length_error_pct;  ///< |measured - truth| / truth * 100
  std::optional<double> width_error_pct;
  std::optional<double> area_error_pct;
};

/// The comparison of one plant's results with its truth.
struct PlantEvaluation {
  std::string session;
  int truth_leaf_count = 0;
  int measured_leaf_count = 0;
  std::vector<LeafMatch> matches;
  int missed_leaves = 0;    ///< truth leaves with no measured leaf
  int spurious_leaves = 0;  ///< measured leaves with no truth leaf
  std::optional<double> stem_height_error_pct;
  std::optional<double> plant_height_error_pct;
  std::optional<double> stem_diameter_error_mm;
};

/// Pairs leaves by position and computes the errors. Never reads anything but its arguments.
PlantEvaluation evaluatePlant(const PlantTraits& measured, const PlantTruth& truth,
                              const LeafMatchParams& params = {});

/// Order statistics of a set of errors.
struct ErrorSummary {
  std::size_t count = 0;
  double median = 0, mean = 0, p75 = 0, max = 0;
};

/// Summary of `values`; all zero for an empty set.
ErrorSummary summarise(std::vector<double> values);

/// Accuracy over many plants, as printed by `phenoarm-cli evaluate` and the benchmark.
struct AccuracyReport {
  std::size_t plants = 0;
  double leaf_count_exact_rate = 0;  ///< fraction of plants with the exact leaf count
  double leaf_recall = 0;            ///< matched truth leaves / all truth leaves
  std::size_t spurious_leaves = 0;
  ErrorSummary leaf_length_pct, leaf_width_pct, leaf_area_pct;
  ErrorSummary stem_height_pct, plant_height_pct, stem_diameter_mm;
};

/// Aggregates per-plant evaluations.
AccuracyReport aggregate(const std::vector<PlantEvaluation>& plants);

/// The report as an aligned text table.
std::string formatAccuracyReport(const AccuracyReport& report, const std::string& title);

}  // namespace phenoarm::core
