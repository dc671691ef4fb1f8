// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <cmath>

#include "core/trait_observations.h"
#include "core/trait_table.h"

namespace phenoarm::testing {

/// Builds a tidy trait table (core::traitTableColumns) from sessions described by hand.
class TraitTableBuilder {
 public:
  using Cells = std::map<std::string, std::string>;

  /// One session: its plant row (stem height `stem_mm`, empty for not measured) and a leaf row
  /// per (length mm, azimuth deg). `date` is YYYY-MM-DD.
  TraitTableBuilder& session(const std::string& id, const std::string& plant, const std::string& date,
                             const std::string& stem_mm, const std::vector<std::pair<double, double>>& leaves,
                             const std::string& batch = "b1", const std::string& treatment = "mock") {
    const Cells common{{"session_id", id}, {"plant_id", plant}, {"batch", batch}, {"treatment", treatment},
                       {"created_utc", date + "T10:00:00.000Z"}};
    Cells plant_row = common;
    plant_row["level"] = "plant";
    plant_row["stem_height_mm"] = stem_mm;
    plant_row["plant_height_mm"] = "300.0";
    plant_row["leaf_count"] = std::to_string(leaves.size());
    rows_.push_back(row(plant_row));
    for (std::size_t k = 0; k < leaves.size(); ++k) {
      Cells leaf = common;
      leaf["level"] = "leaf";
      leaf["leaf_index"] = std::to_string(k + 1);
      leaf["leaf_length_mm"] = std::to_string(leaves[k].first);
      leaf["leaf_azimuth_deg"] = std::to_string(leaves[k].second);
      rows_.push_back(row(leaf));
    }
    return *this;
  }

  const std::vector<std::vector<std::string>>& table() const { return rows_; }

 private:
  static std::vector<std::string> row(const Cells& cells) {
    std::vector<std::string> out;
    for (const std::string& column : core::traitTableColumns()) {
      const auto it = cells.find(column);
      out.push_back(it == cells.end() ? "" : it->second);
    }
    return out;
  }

  std::vector<std::vector<std::string>> rows_{core::traitTableColumns()};
};

/// Eight plants of batch b1 over four sampling days two days apart, half of them infected
/// (treatment "virus"): stem = 50 mm * 1.05^day * (0.8 if infected), with a +-1 % wobble so a
/// fit has residuals; one leaf per session. `labels` says which plants are infected.
struct InfectionExperiment {
  std::vector<std::vector<std::string>> table;
  core::InfectionLabels labels;
};

inline InfectionExperiment infectionExperiment() {
  TraitTableBuilder b;
  core::InfectionLabels labels;
  const char* dates[] = {"2026-12-01", "2026-12-03", "2026-12-05", "2026-12-07"};
  for (int p = 0; p < 8; ++p) {
    const bool infected = p % 2 == 1;
    const std::string plant = "P" + std::to_string(p);
    labels[plant] = infected;
    for (int d = 0; d < 4; ++d) {
      const double stem = 50.0 * std::pow(1.05, 2 * d) * (infected ? 0.8 : 1.0) * (1 + 0.01 * ((p + d) % 3 - 1));
      b.session(plant + "_" + std::to_string(d), plant, dates[d], std::to_string(stem), {{100.0 + 10 * d, 0}}, "b1",
                infected ? "virus" : "mock");
    }
  }
  return {b.table(), labels};
}

}  // namespace phenoarm::testing
