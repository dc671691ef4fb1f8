// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/trait_observations.h"

/// ELISA OD405 results (the plate reader's table) as the ground truth of the infection
/// diagnosis, and the comparison of per-plant diagnosis calls against them.
namespace phenoarm::core {

/// The thesis's threshold: its healthy plants read below 0.20 OD405; at or above is infected.
inline constexpr double kDefaultElisaThreshold = 0.20;

/// One plant's ELISA result, its wells averaged.
struct ElisaPlant {
  std::string plant_id;
  double od405 = 0;            ///< mean optical density at 405 nm over the plant's wells
  int wells = 0;               ///< rows of the file for this plant
  std::size_t first_line = 0;  ///< 1-based line of its first row, for messages
};

/// An ELISA table as read.
struct ElisaResults {
  std::vector<ElisaPlant> plants;  ///< one per plant id, sorted by id
  std::size_t wells = 0;           ///< data rows read
  char separator = ',';            ///< ',' ';' or '\t', from the header line
  bool decimal_comma = false;      ///< some value was written 0,15 (';' or tab files only)
  /// The plant with this id, or nullptr.
  const ElisaPlant* find(const std::string& plant_id) const;
  /// The plants read from more than one row (their wells were averaged).
  std::vector<const ElisaPlant*> repeated() const;
};

/// Parses an ELISA table: a header naming a plant id column (plant_id, plant, plant id,
/// sample_id, sample) and an OD405 column (od405, OD405, od_405, OD 405, OD405 nm, A405), any
/// case, in any order, more columns ignored; cells separated by ',' ';' or a tab (the one the
/// header uses), double quotes as in RFC 4180, a UTF-8 byte order mark and CRLF line ends
/// accepted. In a ';' or tab separated file a decimal comma (0,153) is read as a point. Rows
/// of one plant (repeated wells) are averaged. Blank lines are skipped. `origin` names the
/// file in messages. Fails with InvalidInput naming the line for an empty file, a header
/// without the two columns, no data rows, a row with too few cells, an empty plant id, and an
/// OD405 cell that is empty or not a finite number (saying to enter the reading or delete the
/// row).
Result<ElisaResults> parseElisaResults(const std::string& text, const std::string& origin);

/// Reads and parses `file` (as parseElisaResults); NotFound or Io naming the file.
Result<ElisaResults> readElisaResults(const std::filesystem::path& file);

/// The ELISA call: infected when od405 >= threshold. The comparison allows 1e-9 OD (far below
/// the reader's 0.001 resolution), so that wells averaging to the threshold in decimals
/// (0.19 and 0.21) count as at the threshold, not below it by a rounding error.
bool elisaInfected(double od405, double threshold);

/// Plant id -> elisaInfected(od405, threshold), e.g. for core::traitObservations.
InfectionLabels elisaLabels(const ElisaResults& results, double threshold);

/// True when the CSV text's header names an OD405 column (an ELISA table, not a labels file).
bool looksLikeElisaTable(const std::string& text);

/// Infection labels from either kind of file: an ELISA table (looksLikeElisaTable) called
/// with `threshold`, else a plant_id,infected labels CSV (parseInfectionLabels). Fails as the
/// parser used does.
Result<InfectionLabels> parseInfectionLabelsOrElisa(const std::string& text,
                                                    const std::string& origin, double threshold);

/// One plant's diagnosis call to be compared (all its leaves and sampling days combined).
struct PlantDiagnosisCall {
  std::string plant_id;
  std::optional<double> p_infected;  ///< empty: none of its images could be diagnosed
  std::string call;                  ///< "positive", "negative" or "uncertain"
  int sessions = 0;                  ///< sessions (sampling days) combined; 0 for image files
  int images = 0;                    ///< leaf images combined
};

/// One plant of either side.
struct DiagnosisComparisonRow {
  std::string plant_id;
  std::optional<double> od405;  ///< empty: no ELISA result
  std::optional<bool> truth;    ///< the ELISA call; empty without a result
  std::string call;             ///< "" when the plant has no diagnosis call
  std::optional<double> p_infected;
  int sessions = 0, images = 0;
};

/// Diagnosis calls against the ELISA, per plant.
struct DiagnosisComparison {
  std::vector<DiagnosisComparisonRow> rows;  ///< every plant of either side, sorted by id
  /// Plants with an ELISA result and a positive or negative call.
  long true_positive = 0, false_positive = 0, true_negative = 0, false_negative = 0;
  std::vector<std::string>
      uncertain;  ///< ELISA-tested plants called "uncertain" (not in the matrix)
  std::vector<std::string> without_call;  ///< ELISA-tested plants with no diagnosed image
  std::vector<std::string>
      without_elisa;  ///< plants of the calls (diagnosed or not) missing from the ELISA table

  long decided() const { return true_positive + false_positive + true_negative + false_negative; }
  /// (TP + TN) / decided; NaN when nothing was decided.
  double accuracy() const;
  /// TP / (TP + FN); NaN without ELISA-infected plants among the decided.
  double sensitivity() const;
  /// TN / (TN + FP); NaN without ELISA-healthy plants among the decided.
  double specificity() const;
};

/// Compares the calls with the ELISA at `threshold` (elisaInfected). A positive call on an
/// infected plant is a true positive, and so on; "uncertain" calls and plants without a
/// probability are counted apart, not in the matrix. Fails with InvalidInput for a plant
/// called twice or a call that is not positive, negative or uncertain.
Result<DiagnosisComparison> compareWithElisa(const ElisaResults& elisa,
                                             const std::vector<PlantDiagnosisCall>& calls,
                                             double threshold);

}  // namespace phenoarm::core
