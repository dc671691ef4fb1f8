// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/batch_statistics.h"
#include "core/ols_effect_test.h"
#include "core/result.h"
#include "core/trait_observations.h"

/// One trait of a trait table summarised for the statistics view and the batch report.
namespace phenoarm::core {

struct TraitAnalysis {
  TraitSelection trait;
  TraitObservations observations;
  /// Per (batch, treatment) group; every group's histogram on the same bins (bin_count equal
  /// bins over the range of all groups' values), so they can be drawn side by side.
  std::vector<GroupStatistics> groups;
  /// The infection effect test of log(trait) on days and infected, when it could be run.
  std::optional<OlsFit> effect;
  /// Why there is no effect test (no infection status, one group only...); empty with one.
  std::string effect_note;
};

/// Analyses the trait `name` (see traitSelection) of `table` (header first, as the tidy export
/// writes it): observations as traitObservations gives them, batch statistics and the effect
/// test. Fails as traitSelection, traitObservations and computeBatchStatistics do; an effect
/// test that cannot be run is not a failure but an `effect_note`.
Result<TraitAnalysis> analyseTrait(const std::vector<std::vector<std::string>>& table, const std::string& name,
                                   DaySource days = DaySource::SessionDate,
                                   const std::optional<InfectionLabels>& labels = std::nullopt, int bin_count = 10);

}  // namespace phenoarm::core
