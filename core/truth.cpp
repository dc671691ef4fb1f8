// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/truth.h"

#include "core/units.h"

#include "core/file_io.h"
#include "core/json_reader.h"

namespace phenoarm::core {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kTruthSchema = "phenoarm.truth/1";

fs::path truthPath(const fs::path& session_dir) {
  return session_dir / "truth" / "truth.json";
}

LeafTruth readLeaf(JsonReader& in, const json& j, const std::string& p) {
  if (!j.is_object()) in.fail(p, "expected an object, found " + std::string(j.type_name()));
  LeafTruth leaf;
  leaf.index = in.integer(j, p, "index", true).value_or(0);
  leaf.length_m = in.number(j, p, "length_mm", true) / kMmPerM;
  leaf.width_m = in.number(j, p, "width_mm", true) / kMmPerM;
  leaf.area_m2 = in.number(j, p, "area_mm2", true) / kMm2PerM2;
  leaf.inclination_rad = in.number(j, p, "inclination_deg", true) / kDegPerRad;
  leaf.azimuth_rad = in.number(j, p, "azimuth_deg", true) / kDegPerRad;
  leaf.base_base = in.vector3(j, p, "base_base", true);
  leaf.tip_base = in.vector3(j, p, "tip_base", true);
  leaf.center_base = in.vector3(j, p, "center_base", true);
  const json& midrib = in.array(j, p, "midrib_base");
  for (std::size_t i = 0; i < midrib.size(); ++i) {
    leaf.midrib_base.push_back(in.toVector3(midrib[i], JsonReader::at(p + ".midrib_base", i)));
  }
  return leaf;
}

}  // namespace

std::string serializeTruth(const PlantTruth& truth) {
  ordered_json j;
  j["schema"] = kTruthSchema;
  j["source"] = truth.source;
  if (truth.simulation_seed) j["simulation_seed"] = *truth.simulation_seed;
  ordered_json plant = {{"leaf_count", truth.leaf_count},
                        {"stem_height_mm", truth.stem_height_m * kMmPerM},
                        {"plant_height_mm", truth.plant_height_m * kMmPerM},
                        {"stem_diameter_mm", truth.stem_diameter_m * kMmPerM}};
  plant["infected"] = truth.infected ? ordered_json(*truth.infected) : ordered_json(nullptr);
  if (truth.infection_severity) plant["infection_severity"] = *truth.infection_severity;
  j["plant"] = plant;
  ordered_json leaves = ordered_json::array();
  for (const LeafTruth& leaf : truth.leaves) {
    ordered_json midrib = ordered_json::array();
    for (const Eigen::Vector3d& p : leaf.midrib_base) midrib.push_back(vector3ToJson(p));
    leaves.push_back(ordered_json{{"index", leaf.index},
                                  {"length_mm", leaf.length_m * kMmPerM},
                                  {"width_mm", leaf.width_m * kMmPerM},
                                  {"area_mm2", leaf.area_m2 * kMm2PerM2},
                                  {"inclination_deg", leaf.inclination_rad * kDegPerRad},
                                  {"azimuth_deg", leaf.azimuth_rad * kDegPerRad},
                                  {"base_base", vector3ToJson(leaf.base_base)},
                                  {"tip_base", vector3ToJson(leaf.tip_base)},
                                  {"center_base", vector3ToJson(leaf.center_base)},
                                  {"midrib_base", midrib}});
  }
  j["leaves"] = leaves;
  return j.dump(2) + "\n";
}

Result<PlantTruth> parseTruth(const std::string& text, const std::string& origin) {
  JsonReader in(origin);
  const std::optional<json> doc = in.parse(text);
  if (!doc) return in.error();
  in.checkSchema(*doc, "phenoarm.truth");
  if (!in.ok()) return in.error();
  const json& j = *doc;
  PlantTruth truth;
  truth.source = in.string(j, "", "source");
  if (const auto it = j.find("simulation_seed"); it != j.end()) {
    if (!it->is_number_unsigned())
      return makeError(ErrorCode::InvalidInput,
                       origin + ": simulation_seed must be a whole number >= 0 (the simulator's "
                       "seed); fix or remove it.");
    truth.simulation_seed = it->get<std::uint64_t>();
  }
  const json& plant = in.object(j, "", "plant", true);
  truth.leaf_count = in.integer(plant, "plant", "leaf_count", true).value_or(0);
  truth.stem_height_m = in.number(plant, "plant", "stem_height_mm", true) / kMmPerM;
  truth.plant_height_m = in.number(plant, "plant", "plant_height_mm", true) / kMmPerM;
  truth.stem_diameter_m = in.number(plant, "plant", "stem_diameter_mm", true) / kMmPerM;
  truth.infected = in.boolean(plant, "plant", "infected");
  if (in.member(plant, "plant", "infection_severity") != nullptr)
    truth.infection_severity = in.number(plant, "plant", "infection_severity");
  const json& leaves = in.array(j, "", "leaves", true);
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    truth.leaves.push_back(readLeaf(in, leaves[i], JsonReader::at("leaves", i)));
  }
  if (!in.ok()) return in.error();
  return truth;
}

Result<PlantTruth> readTruth(const fs::path& session_dir) {
  const fs::path path = truthPath(session_dir);
  Result<std::string> text = readWholeFile(path);
  if (!text) return text.error();
  return parseTruth(*text, path.string());
}

Status writeTruth(const fs::path& session_dir, const PlantTruth& truth) {
  return writeFileAtomically(truthPath(session_dir), serializeTruth(truth));
}

}  // namespace phenoarm::core
