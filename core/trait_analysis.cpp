// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace phenoarm::core {

Result<TraitAnalysis> analyseTrait(const std::vector<std::vector<std::string>>& table, const std::string& name,
                                   DaySource days, const std::optional<InfectionLabels>& labels, int bin_count) {
  auto trait = traitSelection(name);
  if (!trait) return trait.error();
  auto observations = traitObservations(table, *trait, days, labels);
  if (!observations) return observations.error();

  TraitAnalysis analysis;
  analysis.trait = *trait;
  analysis.observations = std::move(*observations);
  const std::vector<GroupedValue> values = groupedValues(analysis.observations);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const GroupedValue& v : values)
    if (std::isfinite(v.value)) lo = std::min(lo, v.value), hi = std::max(hi, v.value);
  HistogramParams bins;
  bins.bin_count = bin_count;
  if (std::isfinite(lo)) bins.range = lo < hi ? std::make_pair(lo, hi) : std::make_pair(lo - 0.5, lo + 0.5);
  auto groups = computeBatchStatistics(values, bins);
  if (!groups) return groups.error();
  analysis.groups = std::move(*groups);

  if (analysis.observations.infection_source.empty()) {
    analysis.effect_note =
        "no infection status: the table has no diagnosis column and no ELISA labels were given";
    return analysis;
  }
  auto fit = testInfectionEffect(effectObservations(analysis.observations));
  if (fit) {
    analysis.effect = std::move(*fit);
  } else {
    analysis.effect_note = fit.error().message;
  }
  return analysis;
}

}  // namespace phenoarm::core
