// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/plant_traits.h"
#include "core/result.h"

namespace phenoarm::core {

/// Schema string of results/traits.json.
inline constexpr const char* kTraitsSchema = "phenoarm.traits/1";

/// Everything results/traits.json holds.
struct TraitsDocument {
  std::string session_id;
  std::string plant_id;
  std::string software;                                   ///< "phenoarm <version>"
  nlohmann::json parameters = nlohmann::json::object();  ///< every parameter the pipeline used
  PlantTraits traits;
  std::size_t points_raw = 0;
  std::size_t points_kept = 0;
  std::map<std::string, double> timing_ms;  ///< per stage, plus "total"
};

/// traits.json text: lengths in mm, areas in mm2, angles in deg; unmeasured traits null.
/// The diagnosis block says "not_run" until a diagnosis exists.
std::string serializeTraits(const TraitsDocument& doc);

/// Parses traits.json; `origin` names the file in error messages.
Result<TraitsDocument> parseTraits(const std::string& text, const std::string& origin);

/// Reads `<session>/results/traits.json`.
Result<TraitsDocument> readTraits(const std::filesystem::path& session_dir);

/// Writes `<session>/results/traits.json` atomically.
Status writeTraits(const std::filesystem::path& session_dir, const TraitsDocument& doc);

}  // namespace phenoarm::core
