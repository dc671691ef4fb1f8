// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/plant_traits.h"
#include "core/result.h"

namespace phenoarm::core {

/// Schema string of results/traits.json.
inline constexpr const char* kTraitsSchema = "phenoarm.traits/1";

/// One leaf image's entry of the "diagnosis" block's per_leaf list
/// (core/session_diagnosis.h writes it).
struct TraitsLeafDiagnosis {
  std::optional<int> leaf_index;      ///< the leaf imaged; empty when the image names none
  std::string file;                   ///< the image, relative to the session
  std::optional<double> probability;  ///< of infection; empty when the image was not diagnosed
  std::string call;   ///< "positive", "negative" or "uncertain"; "" when not diagnosed
  std::string error;  ///< why not diagnosed
  /// Called without texture windows, from the whole-leaf colour alone (the leaf was too
  /// narrow for one): key "leaf_colour_only", written only when true. Empty: unknown (read
  /// from a trait database row stored before its schema 3).
  std::optional<bool> leaf_colour_only = false;
};

/// The "diagnosis" block of traits.json.
struct TraitsDiagnosis {
  /// "positive", "negative", "uncertain", or "not_run" when the session has not been
  /// diagnosed. "" only in documents rebuilt from a trait database that predates diagnoses
  /// (unknown, not "not run").
  std::string call = "not_run";
  std::optional<double> infected_probability;  ///< the plant's; empty when not diagnosed
  std::vector<TraitsLeafDiagnosis> per_leaf;
};

/// The block as JSON (what 'phenoarm-cli diagnose' writes too): {"infected_probability",
/// "call", "per_leaf": [{"leaf_index", "file", "probability", "call", and "leaf_colour_only":
/// true when so} or, for an image that could not be diagnosed, {..., "probability": null,
/// "error"}], "leaves_diagnosed"}. A session not diagnosed has no per_leaf entries and no
/// "leaves_diagnosed", as before diagnoses existed, so unprocessed readers see no change.
nlohmann::ordered_json diagnosisToJson(const TraitsDiagnosis& diagnosis);

/// The per_leaf entry that diagnosed leaf `leaf_index`: the first with that index and a
/// probability (several images of one leaf are combined in the plant's call only); nullptr
/// when no image of the leaf was diagnosed.
const TraitsLeafDiagnosis* leafDiagnosis(const TraitsDiagnosis& diagnosis, int leaf_index);

/// Everything results/traits.json holds.
struct TraitsDocument {
  std::string session_id;
  std::string plant_id;
  std::string software;                                  ///< "phenoarm <version>"
  nlohmann::json parameters = nlohmann::json::object();  ///< every parameter the pipeline used
  PlantTraits traits;
  std::size_t points_raw = 0;
  std::size_t points_kept = 0;
  std::map<std::string, double> timing_ms;  ///< per stage, plus "total"
  TraitsDiagnosis diagnosis;                ///< "not_run" until 'phenoarm-cli diagnose' ran
};

/// traits.json text: lengths in mm, areas in mm2, angles in deg; unmeasured traits null.
/// The diagnosis block says "not_run" until a diagnosis exists.
std::string serializeTraits(const TraitsDocument& doc);

/// Parses traits.json; `origin` names the file in error messages. A file without a diagnosis
/// block reads as "not_run".
Result<TraitsDocument> parseTraits(const std::string& text, const std::string& origin);

/// Reads `<session>/results/traits.json`.
Result<TraitsDocument> readTraits(const std::filesystem::path& session_dir);

/// Writes `<session>/results/traits.json` atomically.
Status writeTraits(const std::filesystem::path& session_dir, const TraitsDocument& doc);

}  // namespace phenoarm::core
