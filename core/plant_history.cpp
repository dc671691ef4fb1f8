// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/plant_history.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace phenoarm::core {
namespace {

Result<TraitObservations> observations(const std::vector<std::vector<std::string>>& table, const char* column,
                                       const char* level, DaySource days) {
  return traitObservations(table, TraitSelection{column, level, std::nullopt}, days);
}

}  // namespace

Result<PlantHistory> plantHistory(const std::vector<std::vector<std::string>>& table, const std::string& plant_id,
                                  DaySource days, const LeafTrackingParams& tracking) {
  auto stem = observations(table, "stem_height_mm", "plant", days);
  if (!stem) return stem.error();
  auto height = observations(table, "plant_height_mm", "plant", days);
  if (!height) return height.error();
  auto length = observations(table, "leaf_length_mm", "leaf", days);
  if (!length) return length.error();
  auto azimuth = observations(table, "leaf_azimuth_deg", "leaf", days);
  if (!azimuth) return azimuth.error();

  PlantHistory history;
  history.plant_id = plant_id;
  std::map<std::string, std::size_t> day_of_session;
  for (std::size_t r = 0; r < stem->rows.size(); ++r) {
    const TraitObservation& o = stem->rows[r];
    if (o.plant_id != plant_id) continue;
    history.batch = o.batch;
    history.treatment = o.treatment;
    HistoryDay d;
    d.session_id = o.session_id;
    d.day = o.day;
    d.stem_height_mm = o.value;
    d.plant_height_mm = height->rows[r].value;  // same plant rows in the same order
    d.infected = o.infected;
    day_of_session[o.session_id] = history.days.size();
    history.days.push_back(std::move(d));
  }
  if (history.days.empty())
    return makeError(ErrorCode::NotFound, "no session of plant " + plant_id + " in the trait table");

  std::vector<std::vector<std::optional<double>>> azimuths(history.days.size());
  for (std::size_t r = 0; r < length->rows.size(); ++r) {
    const TraitObservation& o = length->rows[r];
    const auto it = day_of_session.find(o.session_id);
    if (o.plant_id != plant_id || it == day_of_session.end()) continue;
    history.days[it->second].leaves.push_back(HistoryLeaf{0, o.leaf_index, o.value});
    const double a = azimuth->rows[r].value;
    azimuths[it->second].push_back(std::isnan(a) ? std::nullopt : std::optional<double>(a));
  }

  // Sampling order; leaves bottom to top (the table lists them so, but do not rely on it).
  std::vector<std::size_t> order(history.days.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const HistoryDay& x = history.days[a];
    const HistoryDay& y = history.days[b];
    return x.day != y.day ? x.day < y.day : x.session_id < y.session_id;
  });
  std::vector<HistoryDay> sorted;
  std::vector<DayLeaves> leaves;
  for (const std::size_t i : order) {
    HistoryDay& d = history.days[i];
    std::vector<std::size_t> by_index(d.leaves.size());
    for (std::size_t k = 0; k < by_index.size(); ++k) by_index[k] = k;
    std::sort(by_index.begin(), by_index.end(),
              [&](std::size_t a, std::size_t b) { return d.leaves[a].leaf_index < d.leaves[b].leaf_index; });
    DayLeaves day_leaves;
    std::vector<HistoryLeaf> ordered;
    for (const std::size_t k : by_index) {
      ordered.push_back(d.leaves[k]);
      day_leaves.azimuth_deg.push_back(azimuths[i][k]);
    }
    d.leaves = std::move(ordered);
    leaves.push_back(std::move(day_leaves));
    sorted.push_back(std::move(d));
  }
  history.days = std::move(sorted);

  const LeafTracks tracks = trackLeafIdentities(leaves, tracking);
  history.leaf_identities = tracks.count;
  for (std::size_t d = 0; d < history.days.size(); ++d)
    for (std::size_t k = 0; k < history.days[d].leaves.size(); ++k)
      history.days[d].leaves[k].identity = tracks.identity[d][k];
  return history;
}

}  // namespace phenoarm::core
