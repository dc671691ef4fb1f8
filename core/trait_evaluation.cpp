// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <tuple>

#include "core/units.h"

namespace phenoarm::core {
namespace {

std::optional<double> percentError(const std::optional<double>& measured, double truth) {
  if (!measured || truth <= 0) return std::nullopt;
  return std::abs(*measured - truth) / truth * 100.0;
}

void collect(std::vector<double>& out, const std::optional<double>& value) {
  if (value) out.push_back(*value);
}

std::string summaryRow(const char* name, const ErrorSummary& s, const char* unit) {
  char line[160];
  std::snprintf(line, sizeof line, "  %-22s %5zu %9.2f %9.2f %9.2f %9.2f  %s\n", name, s.count, s.median, s.mean,
                s.p75, s.max, unit);
  return line;
}

}  // namespace

PlantEvaluation evaluatePlant(const PlantTraits& measured, const PlantTruth& truth, const LeafMatchParams& params) {
  PlantEvaluation eval;
  eval.truth_leaf_count = truth.leaf_count;
  eval.measured_leaf_count = measured.leaf_count;

  // Greedy nearest-first pairing by centre distance: unambiguous for leaves that are
  // centimetres apart, and a leaf pairs at most once.
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t t = 0; t < truth.leaves.size(); ++t) {
    for (std::size_t m = 0; m < measured.leaves.size(); ++m) {
      const double center = (truth.leaves[t].center_base - measured.leaves[m].center_base).norm();
      const double base = (truth.leaves[t].base_base - measured.leaves[m].base_base).norm();
      if (center <= params.max_center_distance_m && base <= params.max_base_distance_m) {
        candidates.emplace_back(center, t, m);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> truth_used(truth.leaves.size(), false), measured_used(measured.leaves.size(), false);
  for (const auto& [distance, t, m] : candidates) {
    if (truth_used[t] || measured_used[m]) continue;
    truth_used[t] = measured_used[m] = true;
    const LeafTruth& lt = truth.leaves[t];
    const LeafTraits& lm = measured.leaves[m];
    eval.matches.push_back({lt.index, lm.index, percentError(lm.length_m, lt.length_m),
                            percentError(lm.width_m, lt.width_m), percentError(lm.area_m2, lt.area_m2)});
  }
  eval.missed_leaves = static_cast<int>(std::count(truth_used.begin(), truth_used.end(), false));
  eval.spurious_leaves = static_cast<int>(std::count(measured_used.begin(), measured_used.end(), false));
  eval.stem_height_error_pct = percentError(measured.stem_height_m, truth.stem_height_m);
  eval.plant_height_error_pct = percentError(measured.plant_height_m, truth.plant_height_m);
  if (measured.stem_diameter_m) {
    eval.stem_diameter_error_mm = std::abs(*measured.stem_diameter_m - truth.stem_diameter_m) * kMmPerM;
  }
  return eval;
}

ErrorSummary summarise(std::vector<double> values) {
  ErrorSummary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  s.median = quantile(0.5);
  s.p75 = quantile(0.75);
  s.max = values.back();
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return s;
}

AccuracyReport aggregate(const std::vector<PlantEvaluation>& plants) {
  AccuracyReport r;
  r.plants = plants.size();
  std::vector<double> length, width, area, stem, height, diameter;
  std::size_t exact = 0, truth_leaves = 0, matched = 0;
  for (const PlantEvaluation& p : plants) {
    exact += p.truth_leaf_count == p.measured_leaf_count;
    truth_leaves += static_cast<std::size_t>(p.truth_leaf_count);
    matched += p.matches.size();
    r.spurious_leaves += static_cast<std::size_t>(p.spurious_leaves);
    for (const LeafMatch& m : p.matches) {
      collect(length, m.length_error_pct);
      collect(width, m.width_error_pct);
      collect(area, m.area_error_pct);
    }
    collect(stem, p.stem_height_error_pct);
    collect(height, p.plant_height_error_pct);
    collect(diameter, p.stem_diameter_error_mm);
  }
  if (!plants.empty()) r.leaf_count_exact_rate = static_cast<double>(exact) / static_cast<double>(plants.size());
  if (truth_leaves > 0) r.leaf_recall = static_cast<double>(matched) / static_cast<double>(truth_leaves);
  r.leaf_length_pct = summarise(length);
  r.leaf_width_pct = summarise(width);
  r.leaf_area_pct = summarise(area);
  r.stem_height_pct = summarise(stem);
  r.plant_height_pct = summarise(height);
  r.stem_diameter_mm = summarise(diameter);
  return r;
}

std::string formatAccuracyReport(const AccuracyReport& r, const std::string& title) {
  char head[256];
  std::snprintf(head, sizeof head,
                "%s\n  plants %zu, leaf count exact %.1f %%, leaf recall %.1f %%, spurious leaves %zu\n"
                "  %-22s %5s %9s %9s %9s %9s\n",
                title.c_str(), r.plants, r.leaf_count_exact_rate * 100, r.leaf_recall * 100, r.spurious_leaves,
                "error", "n", "median", "mean", "p75", "max");
  return head + summaryRow("leaf length", r.leaf_length_pct, "%") + summaryRow("leaf width", r.leaf_width_pct, "%") +
         summaryRow("leaf area", r.leaf_area_pct, "%") + summaryRow("stem height", r.stem_height_pct, "%") +
         summaryRow("plant height", r.plant_height_pct, "%") + summaryRow("stem diameter", r.stem_diameter_mm, "mm");
}

}  // namespace phenoarm::core
