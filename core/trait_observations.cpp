// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_observations.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/trait_table.h"

namespace phenoarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// A yes/no call; nullopt for a word that is not one.
std::optional<bool> parseCall(const std::string& cell) {
  const std::string v = lower(trim(cell));
  if (v == "1" || v == "true" || v == "yes" || v == "infected" || v == "positive") return true;
  if (v == "0" || v == "false" || v == "no" || v == "healthy" || v == "negative") return false;
  return std::nullopt;
}

bool parseNumber(const std::string& cell, double& out) {
  const std::string v = trim(cell);
  if (v.empty()) return false;
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return end == v.c_str() + v.size() && std::isfinite(out);
}

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
long long daysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const int era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return static_cast<long long>(era) * 146097 + doe - 719468;
}

// The calendar date of an ISO 8601 timestamp "YYYY-MM-DD..." (UTC, as the manifest writes it).
std::optional<long long> isoDay(const std::string& text) {
  int y = 0, m = 0, d = 0;
  if (text.size() < 10 || text[4] != '-' || text[7] != '-') return std::nullopt;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return std::nullopt;
  }
  y = std::stoi(text.substr(0, 4));
  m = std::stoi(text.substr(5, 2));
  d = std::stoi(text.substr(8, 2));
  static const int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (m < 1 || m > 12 || d < 1 || d > kDays[m - 1]) return std::nullopt;
  return daysFromCivil(y, m, d);
}

// Column index by name, or -1.
int columnIndex(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

}  // namespace

std::string TraitObservation::label() const {
  std::string s = "session " + session_id + " plant " + plant_id;
  if (leaf_index > 0) s += " leaf " + std::to_string(leaf_index);
  return s;
}

Result<TraitSelection> traitSelection(const std::string& name) {
  static const std::map<std::string, TraitSelection> kTraits = {
      {"stem_height", {"stem_height_mm", "plant", std::nullopt}},
      {"plant_height", {"plant_height_mm", "plant", std::nullopt}},
      {"stem_diameter", {"stem_diameter_mm", "plant", std::nullopt}},
      {"leaf_count", {"leaf_count", "plant", std::nullopt}},
      {"leaf_length", {"leaf_length_mm", "leaf", std::nullopt}},
      {"leaf_width", {"leaf_width_mm", "leaf", std::nullopt}},
      {"leaf_area", {"leaf_area_mm2", "leaf", std::nullopt}},
  };
  const auto it = kTraits.find(name);
  if (it != kTraits.end()) return it->second;
  std::string names;
  for (const auto& [k, v] : kTraits) names += (names.empty() ? "" : ", ") + k;
  return makeError(ErrorCode::InvalidInput, "unknown trait '" + name + "'; use one of " + names);
}

Result<InfectionLabels> parseInfectionLabels(const std::string& csv_text,
                                             const std::string& origin) {
  auto rows = parseCsv(csv_text);
  if (!rows) return makeError(rows.error().code, origin + ": " + rows.error().message);
  if (rows->empty()) {
    return makeError(
        ErrorCode::InvalidInput,
        origin + ": empty; expected a header 'plant_id,infected' and one row per plant");
  }
  std::vector<std::string> header;
  for (const auto& h : rows->front()) header.push_back(lower(trim(h)));
  const int id_col = columnIndex(header, "plant_id"), inf_col = columnIndex(header, "infected");
  if (id_col < 0 || inf_col < 0) {
    return makeError(ErrorCode::InvalidInput,
                     origin +
                         ": the header must name the columns plant_id and infected "
                         "(e.g. 'plant_id,infected')");
  }
  InfectionLabels labels;
  for (std::size_t r = 1; r < rows->size(); ++r) {
    const auto& row = (*rows)[r];
    const std::string line = origin + " line " + std::to_string(r + 1);
    if (row.size() == 1 && trim(row[0]).empty()) continue;  // blank line
    if (static_cast<int>(row.size()) <= std::max(id_col, inf_col)) {
      return makeError(ErrorCode::InvalidInput,
                       line + ": has " + std::to_string(row.size()) +
                           " cells, fewer than the header's plant_id and infected columns");
    }
    const std::string id = trim(row[id_col]);
    const auto call = parseCall(row[inf_col]);
    if (id.empty()) return makeError(ErrorCode::InvalidInput, line + ": the plant_id is empty");
    if (!call) {
      return makeError(ErrorCode::InvalidInput,
                       line + ": infected is '" + row[inf_col] +
                           "'; write 1/0, true/false, yes/no, infected/healthy or "
                           "positive/negative");
    }
    const auto [it, inserted] = labels.emplace(id, *call);
    if (!inserted && it->second != *call) {
      return makeError(ErrorCode::InvalidInput,
                       line + ": plant " + id + " is listed again with a different call");
    }
  }
  return labels;
}

Result<TraitObservations> traitObservations(const std::vector<std::vector<std::string>>& table,
                                            const TraitSelection& trait, DaySource days,
                                            const std::optional<InfectionLabels>& labels) {
  if (table.empty()) return makeError(ErrorCode::InvalidInput, "trait table: empty (no header)");
  const auto& header = table.front();
  std::vector<std::string> required = {"session_id", "plant_id",   "batch",     "treatment",
                                       "level",      "leaf_index", trait.column};
  required.push_back(days == DaySource::SessionDate ? "created_utc" : "days_after_inoculation");
  std::map<std::string, int> col;
  for (const auto& name : required) {
    col[name] = columnIndex(header, name);
    if (col[name] < 0) {
      return makeError(
          ErrorCode::InvalidInput,
          "trait table: no column '" + name + "'; expected the table 'phenoarm-cli export' writes");
    }
  }
  int diag_col = -1;
  for (const char* name : {"diagnosis", "diagnosis_call", "infected"}) {
    if (diag_col < 0) diag_col = columnIndex(header, name);
  }
  auto line = [](std::size_t r) { return "trait table line " + std::to_string(r + 1); };

  // First pass: widths, the first date per batch, and each session's diagnosis.
  std::map<std::string, long long> first_day;
  std::map<std::string, bool> diagnosis;
  for (std::size_t r = 1; r < table.size(); ++r) {
    const auto& row = table[r];
    if (row.size() != header.size()) {
      return makeError(ErrorCode::InvalidInput, line(r) + ": " + std::to_string(row.size()) +
                                                    " cells, the header has " +
                                                    std::to_string(header.size()));
    }
    if (days == DaySource::SessionDate) {
      const auto day = isoDay(row[col["created_utc"]]);
      if (!day) {
        return makeError(ErrorCode::InvalidInput,
                         line(r) + ": created_utc '" + row[col["created_utc"]] +
                             "' is not an ISO 8601 date (YYYY-MM-DD...); fix the session "
                             "manifest or use the days_after_inoculation column");
      }
      auto [it, inserted] = first_day.emplace(row[col["batch"]], *day);
      if (!inserted) it->second = std::min(it->second, *day);
    }
    if (diag_col >= 0) {
      const std::string cell = lower(trim(row[diag_col]));
      if (cell.empty() || cell == "not_run" || cell == "uncertain") continue;
      const auto call = parseCall(cell);
      if (!call) {
        return makeError(ErrorCode::InvalidInput,
                         line(r) + ": " + header[diag_col] + " is '" + row[diag_col] +
                             "', not a call (positive/negative, infected/healthy, 1/0) "
                             "nor not_run");
      }
      // The plant row holds the session's call; a leaf row's (phenoarm-cli export writes
      // each imaged leaf's own) must not overwrite it.
      if (row[col["level"]] == "plant") diagnosis[row[col["session_id"]]] = *call;
    }
  }

  TraitObservations out;
  // A diagnosis column without a single call (every export has one; undiagnosed sessions say
  // not_run) is no source: the caller should ask for labels, not run a test on nothing.
  out.infection_source = labels ? "labels" : !diagnosis.empty() ? "diagnosis column" : "";
  for (std::size_t r = 1; r < table.size(); ++r) {
    const auto& row = table[r];
    if (row[col["level"]] != trait.level) continue;
    TraitObservation o;
    o.session_id = row[col["session_id"]];
    o.plant_id = row[col["plant_id"]];
    o.batch = row[col["batch"]];
    o.treatment = row[col["treatment"]];
    if (trait.level == "leaf") {
      double k = 0;
      if (!parseNumber(row[col["leaf_index"]], k) || k < 1 || k != std::floor(k)) {
        return makeError(ErrorCode::InvalidInput, line(r) + ": leaf_index '" +
                                                      row[col["leaf_index"]] +
                                                      "' is not a leaf number (1, 2, ...)");
      }
      o.leaf_index = static_cast<int>(k);
      if (trait.leaf_index && o.leaf_index != *trait.leaf_index) continue;
    }
    if (days == DaySource::SessionDate) {
      o.day = static_cast<double>(*isoDay(row[col["created_utc"]]) - first_day[o.batch]);
    } else if (!parseNumber(row[col["days_after_inoculation"]], o.day)) {
      return makeError(ErrorCode::InvalidInput,
                       line(r) + ": days_after_inoculation '" + row[col["days_after_inoculation"]] +
                           "' is not a number; set it in the session or use the "
                           "session dates");
    }
    const std::string& cell = row[col[trait.column]];
    if (trim(cell).empty()) {
      o.value = kNaN;
    } else if (!parseNumber(cell, o.value)) {
      return makeError(ErrorCode::InvalidInput,
                       line(r) + ": " + trait.column + " '" + cell +
                           "' is not a number (leave it empty if unmeasured)");
    }
    if (labels) {
      const auto it = labels->find(o.plant_id);
      if (it != labels->end()) o.infected = it->second;
    } else if (const auto it = diagnosis.find(o.session_id); it != diagnosis.end()) {
      o.infected = it->second;
    }
    if (std::isnan(o.value)) {
      ++out.missing;
    } else if (!o.infected) {
      ++out.unlabelled;
    }
    out.rows.push_back(std::move(o));
  }
  return out;
}

std::vector<GroupedValue> groupedValues(const TraitObservations& observations) {
  std::vector<GroupedValue> out;
  for (const auto& o : observations.rows) out.push_back({o.batch, o.treatment, o.value});
  return out;
}

std::vector<EffectObservation> effectObservations(const TraitObservations& observations) {
  std::vector<EffectObservation> out;
  for (const auto& o : observations.rows) {
    if (std::isnan(o.value) || !o.infected) continue;
    out.push_back({o.label(), o.value, o.day, *o.infected});
  }
  return out;
}

}  // namespace phenoarm::core
