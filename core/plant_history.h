// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/leaf_identity.h"
#include "core/result.h"
#include "core/trait_observations.h"

/// One plant's traits over its sampling days, as the history plots show them.
namespace phenoarm::core {

/// A leaf on one day, under the identity it keeps across days.
struct HistoryLeaf {
  int identity = 0;    ///< 1 = lowest leaf the plant ever showed (core::trackLeafIdentities)
  int leaf_index = 0;  ///< the pipeline's bottom-to-top number on that day
  double length_mm = 0;  ///< NaN when not measured
};

/// One session of the plant.
struct HistoryDay {
  std::string session_id;
  double day = 0;  ///< sampling day (see DaySource)
  double stem_height_mm = 0, plant_height_mm = 0;  ///< NaN when not measured
  std::optional<bool> infected;  ///< the session's diagnosis (or the label given), unknown when none
  std::vector<HistoryLeaf> leaves;  ///< bottom to top
};

/// The plant's sessions in sampling order (day, then session id).
struct PlantHistory {
  std::string plant_id, batch, treatment;
  std::vector<HistoryDay> days;
  int leaf_identities = 0;  ///< leaves tracked over all days
};

/// The history of `plant_id` from a tidy trait table (header first, as `phenoarm-cli export`
/// and TraitStore::exportRows write it); leaves are matched across days by their azimuth and
/// order on the stem. Fails with InvalidInput when the table is malformed (see
/// traitObservations) and NotFound when it has no rows of the plant.
Result<PlantHistory> plantHistory(const std::vector<std::vector<std::string>>& table, const std::string& plant_id,
                                  DaySource days = DaySource::SessionDate,
                                  const LeafTrackingParams& tracking = {});

}  // namespace phenoarm::core
