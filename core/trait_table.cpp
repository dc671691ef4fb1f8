// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_table.h"

#include <cstdio>

#include "core/units.h"

namespace phenoarm::core {
namespace {

// Probabilities to 0.001: finer than any model's calibration.
constexpr int kProbabilityDecimals = 3;

std::string number(const std::optional<double>& value, double factor, int decimals) {
  if (!value) return "";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, *value * factor);
  return text;
}

std::string quoted(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// Empty for a leaf without a call (as its call and probability cells are) and when unknown.
std::string colourOnlyCell(const TraitsLeafDiagnosis* d) {
  if (!d || !d->probability || !d->leaf_colour_only) return "";
  return *d->leaf_colour_only ? "true" : "false";
}

}  // namespace

const std::vector<std::string>& traitTableColumns() {
  static const std::vector<std::string> columns = {
      "session_id",      "plant_id",         "batch",           "treatment",         "days_after_inoculation",
      "created_utc",     "level",            "leaf_index",      "leaf_count",        "stem_height_mm",
      "plant_height_mm", "stem_diameter_mm", "leaf_length_mm",  "leaf_width_mm",     "leaf_area_mm2",
      "leaf_inclination_deg", "leaf_azimuth_deg", "leaf_points",
      // Appended after the traits, so readers that take columns by position keep working.
      "diagnosis_call",  "infected_probability",
      // Leaf rows with a call: "true" when it came from the leaf's colour alone (too narrow for
      // a texture window), else "false".
      "diagnosis_colour_only"};
  return columns;
}

std::vector<std::vector<std::string>> traitTableRows(const SessionManifest& m, const TraitsDocument& doc) {
  const PlantInfo& p = m.plant;
  const std::string dai = p.days_after_inoculation ? std::to_string(*p.days_after_inoculation) : "";
  const PlantTraits& t = doc.traits;
  std::vector<std::vector<std::string>> rows;
  rows.push_back({m.id, p.id, p.batch, p.treatment, dai, m.created, "plant", "", std::to_string(t.leaf_count),
                  number(t.stem_height_m, kMmPerM, 1), number(t.plant_height_m, kMmPerM, 1),
                  number(t.stem_diameter_m, kMmPerM, 2), "", "", "", "", "", "", doc.diagnosis.call,
                  number(doc.diagnosis.infected_probability, 1, kProbabilityDecimals), ""});
  for (const LeafTraits& leaf : t.leaves) {
    const TraitsLeafDiagnosis* diagnosed = leafDiagnosis(doc.diagnosis, leaf.index);
    rows.push_back({m.id, p.id, p.batch, p.treatment, dai, m.created, "leaf", std::to_string(leaf.index), "", "", "",
                    "", number(leaf.length_m, kMmPerM, 1), number(leaf.width_m, kMmPerM, 1),
                    number(leaf.area_m2, kMm2PerM2, 0), number(leaf.inclination_rad, kDegPerRad, 1),
                    number(leaf.azimuth_rad, kDegPerRad, 1), std::to_string(leaf.points),
                    diagnosed ? diagnosed->call : "",
                    number(diagnosed ? diagnosed->probability : std::nullopt, 1, kProbabilityDecimals),
                    colourOnlyCell(diagnosed)});
  }
  return rows;
}

void writeCsv(std::ostream& out, const std::vector<std::string>& header,
              const std::vector<std::vector<std::string>>& rows) {
  auto line = [&out](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << quoted(cells[i]);
    out << "\n";
  };
  line(header);
  for (const auto& row : rows) line(row);
}

Result<std::vector<std::vector<std::string>>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool in_quotes = false;
  std::size_t line = 1, quote_line = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        line += c == '\n';
        cell += c;
      }
    } else if (c == '"') {
      in_quotes = true;
      quote_line = line;
    } else if (c == ',') {
      row.push_back(std::move(cell));
      cell.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      row.push_back(std::move(cell));
      cell.clear();
      rows.push_back(std::move(row));
      row.clear();
      ++line;
    } else {
      cell += c;
    }
  }
  if (in_quotes) {
    return makeError(ErrorCode::InvalidInput, "CSV: the quote opened on line " + std::to_string(quote_line) +
                                                  " is never closed");
  }
  if (!cell.empty() || !row.empty()) {
    row.push_back(std::move(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace phenoarm::core
