// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/batch_statistics.h"
#include "core/ols_effect_test.h"
#include "core/result.h"

namespace phenoarm::core {

/// Which trait of the tidy trait table (core/trait_table.h) to analyse.
struct TraitSelection {
  std::string column;             ///< e.g. "stem_height_mm"
  std::string level;              ///< "plant" or "leaf": the rows that carry the column
  std::optional<int> leaf_index;  ///< leaf rows only: keep just this leaf (bottom = 1)
};

/// The selection for a short trait name: stem_height, plant_height, stem_diameter, leaf_count
/// (plant rows) or leaf_length, leaf_width, leaf_area (leaf rows, every leaf one observation).
/// Fails with InvalidInput listing the names.
Result<TraitSelection> traitSelection(const std::string& name);

/// Where the sampling day comes from.
enum class DaySource {
  /// The session's UTC calendar date (created_utc) minus the first date of the plant's batch
  /// (every row of that batch counts), so batches started on different dates line up at day 0.
  SessionDate,
  /// The days_after_inoculation column as written.
  DaysAfterInoculation,
};

/// Plant id -> infected, e.g. the plate reader's ELISA calls.
using InfectionLabels = std::map<std::string, bool>;

/// One row of the table for the selected trait.
struct TraitObservation {
  std::string session_id, plant_id, batch, treatment;
  int leaf_index = 0;            ///< 0 on plant rows
  double day = 0;                ///< sampling day (see DaySource)
  double value = 0;              ///< the trait in the column's unit; NaN when the cell is empty
  std::optional<bool> infected;  ///< unknown when no label or diagnosis covers the plant
  /// "session S plant P" (+ " leaf K"), for messages.
  std::string label() const;
};

/// The observations of one trait, with what was left out.
struct TraitObservations {
  std::vector<TraitObservation> rows;  ///< every row of the selected level, missing ones too
  std::size_t missing = 0;             ///< rows whose trait cell is empty
  std::size_t unlabelled = 0;          ///< rows with a value but no infection status
  /// "labels", "diagnosis column" (it holds at least one positive or negative call on a plant
  /// row) or "" (none)
  std::string infection_source;
};

/// Parses a labels CSV with a header naming at least `plant_id` and `infected` columns (any
/// order, more columns ignored); infected is 1/0, true/false, yes/no, infected/healthy or
/// positive/negative (any case). `origin` names the file in messages. Fails with InvalidInput
/// naming the line for a missing column, an unknown value, or a plant listed twice with
/// different calls.
Result<InfectionLabels> parseInfectionLabels(const std::string& csv_text,
                                             const std::string& origin);

/// The selected trait's rows of a tidy trait table (`table` = parseCsv() output, header first,
/// as `phenoarm-cli export` writes it). Infection status from `labels` when given (keyed by
/// plant id), else from a `diagnosis`, `diagnosis_call` or `infected` column when the table has
/// one (the call on a session's plant row applies to all its rows; leaf rows' calls are
/// checked but not used; "not_run", "uncertain" and empty mean unknown), else unknown. Fails with InvalidInput naming the line and column for a missing
/// required column, a row of the wrong width, a trait cell that is not a number, or a day
/// that cannot be read.
Result<TraitObservations> traitObservations(
    const std::vector<std::vector<std::string>>& table, const TraitSelection& trait,
    DaySource days = DaySource::SessionDate,
    const std::optional<InfectionLabels>& labels = std::nullopt);

/// The rows as (batch, treatment, value) for computeBatchStatistics (missing ones included,
/// as NaN, so they are counted).
std::vector<GroupedValue> groupedValues(const TraitObservations& observations);

/// The rows with a value and an infection status, for testInfectionEffect.
std::vector<EffectObservation> effectObservations(const TraitObservations& observations);

}  // namespace phenoarm::core
