// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/elisa_results.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include "core/file_io.h"

namespace phenoarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One record of the file and the line it starts on.
struct Record {
  std::size_t line = 0;
  std::vector<std::string> cells;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// A header cell reduced to lower-case letters and digits: "OD_405 " -> "od405".
std::string headerKey(const std::string& cell) {
  std::string out;
  for (const unsigned char c : cell) {
    if (std::isalnum(c)) out += static_cast<char>(std::tolower(c));
  }
  return out;
}

bool isPlantHeader(const std::string& cell) {
  const std::string k = headerKey(cell);
  return k == "plantid" || k == "plant" || k == "sampleid" || k == "sample";
}

bool isOdHeader(const std::string& cell) {
  const std::string k = headerKey(cell);
  return k == "od405" || k == "od405nm" || k == "a405" || k == "abs405";
}

/// The separator the header line uses: ';' or a tab when it has one (outside quotes), else ','.
char detectSeparator(const std::string& text) {
  bool quoted = false;
  bool semicolon = false, tab = false;
  for (const char c : text) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (c == '\n') break;
    semicolon |= c == ';';
    tab |= c == '\t';
  }
  return semicolon ? ';' : tab ? '\t' : ',';
}

/// Splits delimited text into records (RFC 4180 quoting; core::parseCsv reads commas only,
/// plate readers set to a European locale write ';'). Skips a UTF-8 byte order mark and '\r'.
Result<std::vector<Record>> splitRecords(const std::string& text, char sep,
                                         const std::string& origin) {
  std::vector<Record> records;
  Record rec;
  std::string cell;
  bool quoted = false;
  std::size_t line = 1, quote_line = 0;
  std::size_t i = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  rec.line = 1;
  auto endRecord = [&] {
    rec.cells.push_back(std::move(cell));
    cell.clear();
    records.push_back(std::move(rec));
    rec = Record{};
  };
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        line += c == '\n';
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
      quote_line = line;
    } else if (c == sep) {
      rec.cells.push_back(std::move(cell));
      cell.clear();
    } else if (c == '\n') {
      endRecord();
      rec.line = ++line;
    } else if (c != '\r') {
      cell += c;
    }
  }
  if (quoted) {
    return makeError(ErrorCode::InvalidInput, origin + " line " + std::to_string(quote_line) +
                                                  ": a quote (\") is never closed; close it");
  }
  if (!cell.empty() || !rec.cells.empty()) endRecord();
  return records;
}

bool blank(const Record& r) {
  return std::all_of(r.cells.begin(), r.cells.end(),
                     [](const std::string& c) { return trim(c).empty(); });
}

/// A finite number in C syntax (locale-independent); with `decimal_comma` one ',' may stand
/// for the point. NaN when the cell is not one.
double parseOd(std::string v, bool decimal_comma, bool& used_comma) {
  v = trim(v);
  if (decimal_comma && v.find('.') == std::string::npos &&
      std::count(v.begin(), v.end(), ',') == 1) {
    std::replace(v.begin(), v.end(), ',', '.');
    used_comma = true;
  }
  if (!v.empty() && v.front() == '+') v.erase(0, 1);
  double out = kNaN;
  const char* end = v.data() + v.size();
  const auto [ptr, ec] = std::from_chars(v.data(), end, out);
  if (v.empty() || ec != std::errc() || ptr != end || !std::isfinite(out)) return kNaN;
  return out;
}

/// The first non-blank record: the header.
const Record* headerRecord(const std::vector<Record>& records) {
  for (const Record& r : records) {
    if (!blank(r)) return &r;
  }
  return nullptr;
}

int findColumn(const std::vector<std::string>& header, bool (*matches)(const std::string&)) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (matches(header[i])) return static_cast<int>(i);
  }
  return -1;
}

double ratio(long a, long b) {
  return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : kNaN;
}

}  // namespace

const ElisaPlant* ElisaResults::find(const std::string& plant_id) const {
  const auto it =
      std::lower_bound(plants.begin(), plants.end(), plant_id,
                       [](const ElisaPlant& p, const std::string& id) { return p.plant_id < id; });
  return it != plants.end() && it->plant_id == plant_id ? &*it : nullptr;
}

std::vector<const ElisaPlant*> ElisaResults::repeated() const {
  std::vector<const ElisaPlant*> out;
  for (const ElisaPlant& p : plants) {
    if (p.wells > 1) out.push_back(&p);
  }
  return out;
}

Result<ElisaResults> parseElisaResults(const std::string& text, const std::string& origin) {
  const std::string expected =
      "expected a header naming the columns plant_id and od405 (e.g. 'plant_id,od405') and one "
      "row per well";
  ElisaResults out;
  out.separator = detectSeparator(text);
  auto records = splitRecords(text, out.separator, origin);
  if (!records) return records.error();
  const Record* header = headerRecord(*records);
  if (!header) return makeError(ErrorCode::InvalidInput, origin + ": empty; " + expected);
  const int id_col = findColumn(header->cells, isPlantHeader);
  const int od_col = findColumn(header->cells, isOdHeader);
  if (id_col < 0 || od_col < 0) {
    return makeError(ErrorCode::InvalidInput,
                     origin + " line " + std::to_string(header->line) + ": the header has no " +
                         (id_col < 0 ? "plant id" : "OD405") + " column; " + expected +
                         " (accepted spellings: plant_id, plant, sample_id, sample; od405, "
                         "OD405, od_405, OD 405 nm, A405)");
  }
  const bool comma_allowed = out.separator != ',';
  std::map<std::string, ElisaPlant> plants;
  std::map<std::string, double> sums;
  for (const Record* r = header + 1; r != records->data() + records->size(); ++r) {
    if (blank(*r)) continue;
    const std::string line = origin + " line " + std::to_string(r->line);
    if (static_cast<int>(r->cells.size()) <= std::max(id_col, od_col)) {
      return makeError(ErrorCode::InvalidInput,
                       line + ": has " + std::to_string(r->cells.size()) +
                           " cells, fewer than the header's plant id and OD405 columns (is the "
                           "separator '" +
                           std::string(1, out.separator) + "' as in the header?)");
    }
    const std::string id = trim(r->cells[static_cast<std::size_t>(id_col)]);
    const std::string& od_text = r->cells[static_cast<std::size_t>(od_col)];
    if (id.empty()) {
      return makeError(ErrorCode::InvalidInput,
                       line +
                           ": the plant id is empty; write the plant the well belongs to, "
                           "or delete the row (e.g. a blank or standard well)");
    }
    const double od = parseOd(od_text, comma_allowed, out.decimal_comma);
    if (std::isnan(od)) {
      return makeError(
          ErrorCode::InvalidInput,
          line + ": the OD405 of plant " + id +
              (trim(od_text).empty() ? " is empty" : " is '" + trim(od_text) + "', not a number") +
              "; enter the plate reader's reading (e.g. 0.153), or delete the row "
              "if the well was not read");
    }
    auto [it, inserted] = plants.emplace(id, ElisaPlant{id, 0.0, 0, r->line});
    sums[id] += od;
    ++it->second.wells;
    ++out.wells;
    (void)inserted;
  }
  if (plants.empty()) {
    return makeError(ErrorCode::InvalidInput,
                     origin + ": the header is there but no data rows follow; " + expected);
  }
  for (auto& [id, p] : plants) {
    p.od405 = sums[id] / p.wells;
    out.plants.push_back(std::move(p));
  }
  return out;
}

Result<ElisaResults> readElisaResults(const std::filesystem::path& file) {
  auto text = readWholeFile(file);
  if (!text) return text.error();
  return parseElisaResults(*text, file.string());
}

bool elisaInfected(double od405, double threshold) {
  return od405 >= threshold - 1e-9;
}

InfectionLabels elisaLabels(const ElisaResults& results, double threshold) {
  InfectionLabels out;
  for (const ElisaPlant& p : results.plants) out[p.plant_id] = elisaInfected(p.od405, threshold);
  return out;
}

bool looksLikeElisaTable(const std::string& text) {
  auto records = splitRecords(text, detectSeparator(text), "");
  if (!records) return false;
  const Record* header = headerRecord(*records);
  return header && findColumn(header->cells, isOdHeader) >= 0;
}

Result<InfectionLabels> parseInfectionLabelsOrElisa(const std::string& text,
                                                    const std::string& origin, double threshold) {
  if (!looksLikeElisaTable(text)) return parseInfectionLabels(text, origin);
  auto elisa = parseElisaResults(text, origin);
  if (!elisa) return elisa.error();
  return elisaLabels(*elisa, threshold);
}

double DiagnosisComparison::accuracy() const {
  return ratio(true_positive + true_negative, decided());
}
double DiagnosisComparison::sensitivity() const {
  return ratio(true_positive, true_positive + false_negative);
}
double DiagnosisComparison::specificity() const {
  return ratio(true_negative, true_negative + false_positive);
}

Result<DiagnosisComparison> compareWithElisa(const ElisaResults& elisa,
                                             const std::vector<PlantDiagnosisCall>& calls,
                                             double threshold) {
  std::map<std::string, DiagnosisComparisonRow> rows;
  for (const ElisaPlant& p : elisa.plants) {
    DiagnosisComparisonRow& row = rows[p.plant_id];
    row.plant_id = p.plant_id;
    row.od405 = p.od405;
    row.truth = elisaInfected(p.od405, threshold);
  }
  std::map<std::string, bool> seen;
  for (const PlantDiagnosisCall& c : calls) {
    if (!seen.emplace(c.plant_id, true).second) {
      return makeError(
          ErrorCode::InvalidInput,
          "plant " + c.plant_id + " has two diagnosis calls; combine its sessions first");
    }
    if (c.p_infected && c.call != "positive" && c.call != "negative" && c.call != "uncertain") {
      return makeError(ErrorCode::InvalidInput, "plant " + c.plant_id + ": the call '" + c.call +
                                                    "' is not positive, negative or uncertain");
    }
    DiagnosisComparisonRow& row = rows[c.plant_id];
    row.plant_id = c.plant_id;
    if (c.p_infected) row.call = c.call;
    row.p_infected = c.p_infected;
    row.sessions = c.sessions;
    row.images = c.images;
  }
  DiagnosisComparison out;
  for (auto& [id, row] : rows) {
    if (!row.truth) {
      out.without_elisa.push_back(id);
    } else if (row.call.empty()) {
      out.without_call.push_back(id);
    } else if (row.call == "uncertain") {
      out.uncertain.push_back(id);
    } else {
      const bool positive = row.call == "positive";
      (*row.truth ? (positive ? out.true_positive : out.false_negative)
                  : (positive ? out.false_positive : out.true_negative))++;
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace phenoarm::core
