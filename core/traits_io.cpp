// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/traits_io.h"

#include "core/file_io.h"
#include "core/json_reader.h"
#include "core/units.h"

namespace phenoarm::core {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

fs::path traitsPath(const fs::path& session_dir) { return session_dir / "results" / "traits.json"; }

ordered_json scaled(const std::optional<double>& value, double factor) {
  return value ? ordered_json(*value * factor) : ordered_json(nullptr);
}

std::optional<double> readScaled(JsonReader& in, const json& obj, const std::string& path, const char* key,
                                 double factor) {
  const json* value = in.member(obj, path, key);
  if (value == nullptr) return std::nullopt;
  return in.number(obj, path, key) / factor;
}

ordered_json leafToJson(const LeafTraits& leaf) {
  ordered_json skeleton = ordered_json::array();
  for (const Eigen::Vector3d& p : leaf.skeleton_base) skeleton.push_back(vector3ToJson(p));
  ordered_json j{
      {"index", leaf.index},
      {"length_mm", scaled(leaf.length_m, kMmPerM)},
      {"width_mm", scaled(leaf.width_m, kMmPerM)},
      {"area_mm2", scaled(leaf.area_m2, kMm2PerM2)},
      {"inclination_deg", scaled(leaf.inclination_rad, kDegPerRad)},
      {"azimuth_deg", scaled(leaf.azimuth_rad, kDegPerRad)},
      {"points", leaf.points},
      {"base_base", vector3ToJson(leaf.base_base)},
      {"tip_base", vector3ToJson(leaf.tip_base)},
      {"center_base", vector3ToJson(leaf.center_base)},
      {"center_normal_base",
       leaf.center_normal_base ? vector3ToJson(*leaf.center_normal_base) : ordered_json(nullptr)},
      {"skeleton_base", skeleton},
  };
  // An extra key, on the whorl leaf only (readers ignore keys they do not know): leaf imaging
  // takes the rolled whorl last and the GUI marks it, also for a session read back.
  if (leaf.whorl) j["whorl"] = true;
  return j;
}

LeafTraits leafFromJson(JsonReader& in, const json& j, const std::string& p) {
  if (!j.is_object()) in.fail(p, "expected an object, found " + std::string(j.type_name()));
  LeafTraits leaf;
  leaf.index = in.integer(j, p, "index", true).value_or(0);
  leaf.length_m = readScaled(in, j, p, "length_mm", kMmPerM);
  leaf.width_m = readScaled(in, j, p, "width_mm", kMmPerM);
  leaf.area_m2 = readScaled(in, j, p, "area_mm2", kMm2PerM2);
  leaf.inclination_rad = readScaled(in, j, p, "inclination_deg", kDegPerRad);
  leaf.azimuth_rad = readScaled(in, j, p, "azimuth_deg", kDegPerRad);
  leaf.points = static_cast<std::size_t>(in.integer(j, p, "points").value_or(0));
  leaf.base_base = in.vector3(j, p, "base_base");
  leaf.tip_base = in.vector3(j, p, "tip_base");
  leaf.center_base = in.vector3(j, p, "center_base");
  if (in.member(j, p, "center_normal_base") != nullptr) {
    leaf.center_normal_base = in.vector3(j, p, "center_normal_base");
  }
  leaf.whorl = in.boolean(j, p, "whorl").value_or(false);
  const json& skeleton = in.array(j, p, "skeleton_base");
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    leaf.skeleton_base.push_back(in.toVector3(skeleton[i], JsonReader::at(p + ".skeleton_base", i)));
  }
  return leaf;
}


bool isPlantCall(const std::string& call) {
  return call == "positive" || call == "negative" || call == "uncertain" || call == "not_run";
}

TraitsDiagnosis diagnosisFromJson(JsonReader& in, const json& j) {
  const std::string p = "diagnosis";
  TraitsDiagnosis d;
  if (in.member(j, p, "call") != nullptr) d.call = in.string(j, p, "call");
  if (!isPlantCall(d.call))
    in.fail(p + ".call", "'" + d.call +
                             "' is not positive, negative, uncertain or not_run; run "
                             "'phenoarm-cli diagnose' on the session again");
  if (in.member(j, p, "infected_probability") != nullptr)
    d.infected_probability = in.number(j, p, "infected_probability");
  const json& per_leaf = in.array(j, p, "per_leaf");
  for (std::size_t i = 0; i < per_leaf.size(); ++i) {
    const std::string lp = JsonReader::at(p + ".per_leaf", i);
    const json& e = per_leaf[i];
    if (!e.is_object()) {
      in.fail(lp, "expected an object, found " + std::string(e.type_name()));
      break;
    }
    TraitsLeafDiagnosis leaf;
    leaf.leaf_index = in.integer(e, lp, "leaf_index");
    leaf.file = in.string(e, lp, "file");
    if (in.member(e, lp, "probability") != nullptr) leaf.probability = in.number(e, lp, "probability");
    leaf.call = in.string(e, lp, "call");
    leaf.error = in.string(e, lp, "error");
    leaf.leaf_colour_only = in.boolean(e, lp, "leaf_colour_only").value_or(false);
    d.per_leaf.push_back(std::move(leaf));
  }
  return d;
}

}  // namespace

ordered_json diagnosisToJson(const TraitsDiagnosis& d) {
  ordered_json j{{"infected_probability", d.infected_probability ? ordered_json(*d.infected_probability)
                                                                  : ordered_json(nullptr)},
                 {"call", d.call},
                 {"per_leaf", ordered_json::array()}};
  if (d.per_leaf.empty() && !d.infected_probability) return j;
  std::size_t diagnosed = 0;
  for (const TraitsLeafDiagnosis& l : d.per_leaf) {
    ordered_json e;
    e["leaf_index"] = l.leaf_index ? ordered_json(*l.leaf_index) : ordered_json(nullptr);
    e["file"] = l.file;
    e["probability"] = l.probability ? ordered_json(*l.probability) : ordered_json(nullptr);
    if (l.probability) {
      e["call"] = l.call;
      if (l.leaf_colour_only.value_or(false)) e["leaf_colour_only"] = true;
      ++diagnosed;
    } else {
      e["error"] = l.error;
    }
    j["per_leaf"].push_back(e);
  }
  j["leaves_diagnosed"] = diagnosed;
  return j;
}

const TraitsLeafDiagnosis* leafDiagnosis(const TraitsDiagnosis& d, int leaf_index) {
  for (const TraitsLeafDiagnosis& l : d.per_leaf) {
    if (l.leaf_index == leaf_index && l.probability) return &l;
  }
  return nullptr;
}

std::string serializeTraits(const TraitsDocument& doc) {
  const PlantTraits& t = doc.traits;
  ordered_json j;
  j["schema"] = kTraitsSchema;
  j["session"] = doc.session_id;
  j["plant_id"] = doc.plant_id;
  j["software"] = doc.software;
  j["parameters"] = ordered_json(doc.parameters);
  j["plant"] = ordered_json{{"leaf_count", t.leaf_count},
                            {"stem_height_mm", scaled(t.stem_height_m, kMmPerM)},
                            {"plant_height_mm", scaled(t.plant_height_m, kMmPerM)},
                            {"stem_diameter_mm", scaled(t.stem_diameter_m, kMmPerM)},
                            {"soil_height_base_m", t.soil_height_m}};
  ordered_json leaves = ordered_json::array();
  for (const LeafTraits& leaf : t.leaves) leaves.push_back(leafToJson(leaf));
  j["leaves"] = leaves;
  j["diagnosis"] = diagnosisToJson(doc.diagnosis);
  j["quality"] = ordered_json{{"points_raw", doc.points_raw}, {"points_kept", doc.points_kept}, {"warnings", t.warnings}};
  ordered_json timing = ordered_json::object();
  for (const auto& [stage, ms] : doc.timing_ms) timing[stage] = ms;
  j["timing_ms"] = timing;
  return j.dump(2) + "\n";
}

Result<TraitsDocument> parseTraits(const std::string& text, const std::string& origin) {
  JsonReader in(origin);
  const std::optional<json> parsed = in.parse(text);
  if (!parsed) return in.error();
  const json& j = *parsed;
  in.checkSchema(j, "phenoarm.traits");
  TraitsDocument doc;
  doc.session_id = in.string(j, "", "session");
  doc.plant_id = in.string(j, "", "plant_id");
  doc.software = in.string(j, "", "software");
  if (const json* params = in.member(j, "", "parameters")) doc.parameters = *params;
  const json& plant = in.object(j, "", "plant", true);
  doc.traits.leaf_count = in.integer(plant, "plant", "leaf_count", true).value_or(0);
  doc.traits.stem_height_m = readScaled(in, plant, "plant", "stem_height_mm", kMmPerM);
  doc.traits.plant_height_m = readScaled(in, plant, "plant", "plant_height_mm", kMmPerM);
  doc.traits.stem_diameter_m = readScaled(in, plant, "plant", "stem_diameter_mm", kMmPerM);
  doc.traits.soil_height_m = in.number(plant, "plant", "soil_height_base_m");
  const json& leaves = in.array(j, "", "leaves");
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    doc.traits.leaves.push_back(leafFromJson(in, leaves[i], JsonReader::at("leaves", i)));
  }
  doc.diagnosis = diagnosisFromJson(in, in.object(j, "", "diagnosis"));
  const json& quality = in.object(j, "", "quality");
  doc.points_raw = static_cast<std::size_t>(in.number(quality, "quality", "points_raw"));
  doc.points_kept = static_cast<std::size_t>(in.number(quality, "quality", "points_kept"));
  const json& warnings = in.array(quality, "quality", "warnings");
  for (std::size_t i = 0; i < warnings.size(); ++i) {
    if (warnings[i].is_string()) {
      doc.traits.warnings.push_back(warnings[i].get<std::string>());
    } else {
      in.fail(JsonReader::at("quality.warnings", i), "expected a string");
    }
  }
  const json& timing = in.object(j, "", "timing_ms");
  for (auto it = timing.begin(); it != timing.end(); ++it) {
    doc.timing_ms[it.key()] = in.number(timing, "timing_ms", it.key().c_str());
  }
  if (!in.ok()) return in.error();
  return doc;
}

Result<TraitsDocument> readTraits(const fs::path& session_dir) {
  const fs::path path = traitsPath(session_dir);
  auto text = readWholeFile(path);
  if (!text) return text.error();
  return parseTraits(*text, path.string());
}

Status writeTraits(const fs::path& session_dir, const TraitsDocument& doc) {
  return writeFileAtomically(traitsPath(session_dir), serializeTraits(doc));
}

}  // namespace phenoarm::core
