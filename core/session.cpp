// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/session.h"

#include <cctype>

#include "core/file_io.h"
#include "core/json_reader.h"
#include "core/pcd_io.h"

namespace phenoarm::core {

bool isValidPlantId(const std::string& id) {
  if (id.empty() || id.size() > 64 || id == "." || id == "..") return false;
  for (char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') return false;
  return true;
}

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kManifestName = "session.json";

PlantInfo readPlant(JsonReader& in, const json& j) {
  const std::string p = "plant";
  PlantInfo plant;
  plant.id = in.string(j, p, "id");
  plant.batch = in.string(j, p, "batch");
  plant.treatment = in.string(j, p, "treatment");
  plant.days_after_inoculation = in.integer(j, p, "days_after_inoculation");
  plant.notes = in.string(j, p, "notes");
  plant.extra =
      JsonReader::unknownKeys(j, {"id", "batch", "treatment", "days_after_inoculation", "notes"});
  return plant;
}

std::map<std::string, DeviceInfo> readDevices(JsonReader& in, const json& j) {
  std::map<std::string, DeviceInfo> devices;
  for (const auto& [kind, entry] : j.items()) {
    if (!entry.is_object()) {
      in.fail("devices." + kind, "expected an object, found " + std::string(entry.type_name()));
      continue;
    }
    DeviceInfo& info = devices[kind];
    for (const auto& [key, value] : entry.items())
      info[key] = value.is_string() ? value.get<std::string>() : value.dump();
  }
  return devices;
}

Intrinsics readIntrinsics(JsonReader& in, const json& j, const std::string& p) {
  Intrinsics k;
  k.width = in.integer(j, p, "width").value_or(0);
  k.height = in.integer(j, p, "height").value_or(0);
  k.fx = in.number(j, p, "fx");
  k.fy = in.number(j, p, "fy");
  k.cx = in.number(j, p, "cx");
  k.cy = in.number(j, p, "cy");
  k.distortion = in.numbers(j, p, "distortion");
  k.extra = JsonReader::unknownKeys(j, {"width", "height", "fx", "fy", "cx", "cy", "distortion"});
  return k;
}

CalibrationInfo readCalibration(JsonReader& in, const json& j) {
  const std::string p = "calibration";
  CalibrationInfo c;
  c.T_flange_tof = in.pose(j, p, "T_flange_tof", true);
  c.T_flange_dslr = in.pose(j, p, "T_flange_dslr");
  c.T_flange_gripper = in.pose(j, p, "T_flange_gripper");
  c.tof_intrinsics = readIntrinsics(in, in.object(j, p, "tof_intrinsics"), p + ".tof_intrinsics");
  c.dslr_intrinsics =
      readIntrinsics(in, in.object(j, p, "dslr_intrinsics"), p + ".dslr_intrinsics");
  c.source = in.string(j, p, "source");
  c.extra = JsonReader::unknownKeys(j, {"T_flange_tof", "T_flange_dslr", "T_flange_gripper",
                                        "tof_intrinsics", "dslr_intrinsics", "source"});
  return c;
}

Workspace readWorkspace(JsonReader& in, const json& j) {
  const std::string p = "workspace";
  Workspace w;
  w.table_height_m = in.number(j, p, "table_height_m");
  w.crop_min_base = in.vector3(j, p, "crop_min_base");
  w.crop_max_base = in.vector3(j, p, "crop_max_base");
  w.extra = JsonReader::unknownKeys(j, {"table_height_m", "crop_min_base", "crop_max_base"});
  return w;
}

// A data file named in the manifest must stay inside the session folder, so a copied or zipped
// session is complete.
std::string readRelativeFile(JsonReader& in, const json& j, const std::string& p) {
  std::string file = in.string(j, p, "file", true);
  const fs::path path = fs::path(file).lexically_normal();
  if (in.ok() && (file.empty() || path.is_absolute() || *path.begin() == "..")) {
    in.fail(JsonReader::join(p, "file"),
            "\"" + file + "\" must be a path relative to the session folder");
  }
  return file;
}

ViewRecord readView(JsonReader& in, const json& j, const std::string& p) {
  if (!j.is_object()) in.fail(p, "expected an object, found " + std::string(j.type_name()));
  ViewRecord v;
  v.file = readRelativeFile(in, j, p);
  v.T_base_flange = in.pose(j, p, "T_base_flange", true);
  v.controller_pose = in.string(j, p, "controller_pose");
  v.time = in.string(j, p, "time");
  v.extra = JsonReader::unknownKeys(j, {"file", "T_base_flange", "controller_pose", "time"});
  return v;
}

ImageRecord readImage(JsonReader& in, const json& j, const std::string& p) {
  if (!j.is_object()) in.fail(p, "expected an object, found " + std::string(j.type_name()));
  ImageRecord r;
  r.file = readRelativeFile(in, j, p);
  r.T_base_flange = in.pose(j, p, "T_base_flange", true);
  r.leaf_index = in.integer(j, p, "leaf_index");
  r.purpose = in.string(j, p, "purpose");
  r.time = in.string(j, p, "time");
  r.extra = JsonReader::unknownKeys(j, {"file", "T_base_flange", "leaf_index", "purpose", "time"});
  return r;
}

/// Appends the keys of `extra` that the writer did not already write.
void appendExtra(ordered_json& out, const json& extra) {
  if (!extra.is_object()) return;
  for (const auto& [key, value] : extra.items()) {
    if (!out.contains(key)) out[key] = ordered_json(value);
  }
}

ordered_json intrinsicsToJson(const Intrinsics& k, bool with_distortion) {
  ordered_json j = {{"width", k.width}, {"height", k.height}, {"fx", k.fx},
                    {"fy", k.fy},       {"cx", k.cx},         {"cy", k.cy}};
  if (with_distortion || !k.distortion.empty()) j["distortion"] = k.distortion;
  appendExtra(j, k.extra);
  return j;
}

ordered_json manifestToJson(const SessionManifest& m) {
  ordered_json j;
  j["schema"] = kSessionSchema;
  j["id"] = m.id;
  j["created"] = m.created;
  ordered_json plant = {
      {"id", m.plant.id}, {"batch", m.plant.batch}, {"treatment", m.plant.treatment}};
  plant["days_after_inoculation"] = m.plant.days_after_inoculation
                                        ? ordered_json(*m.plant.days_after_inoculation)
                                        : ordered_json(nullptr);
  plant["notes"] = m.plant.notes;
  appendExtra(plant, m.plant.extra);
  j["plant"] = plant;
  j["operator"] = m.operator_name;
  ordered_json devices = ordered_json::object();
  for (const auto& [kind, info] : m.devices) devices[kind] = info;
  j["devices"] = devices;
  const CalibrationInfo& c = m.calibration;
  ordered_json calib = {{"T_flange_tof", poseToJson(c.T_flange_tof)},
                        {"T_flange_dslr", poseToJson(c.T_flange_dslr)},
                        {"T_flange_gripper", poseToJson(c.T_flange_gripper)},
                        {"tof_intrinsics", intrinsicsToJson(c.tof_intrinsics, false)},
                        {"dslr_intrinsics", intrinsicsToJson(c.dslr_intrinsics, true)},
                        {"source", c.source}};
  appendExtra(calib, c.extra);
  j["calibration"] = calib;
  ordered_json ws = {{"table_height_m", m.workspace.table_height_m},
                     {"crop_min_base", vector3ToJson(m.workspace.crop_min_base)},
                     {"crop_max_base", vector3ToJson(m.workspace.crop_max_base)}};
  appendExtra(ws, m.workspace.extra);
  j["workspace"] = ws;
  ordered_json views = ordered_json::array();
  for (const ViewRecord& v : m.views) {
    ordered_json e = {{"file", v.file},
                      {"T_base_flange", poseToJson(v.T_base_flange)},
                      {"controller_pose", v.controller_pose},
                      {"time", v.time}};
    appendExtra(e, v.extra);
    views.push_back(e);
  }
  j["views"] = views;
  ordered_json images = ordered_json::array();
  for (const ImageRecord& r : m.images) {
    ordered_json e = {{"file", r.file}, {"T_base_flange", poseToJson(r.T_base_flange)}};
    e["leaf_index"] = r.leaf_index ? ordered_json(*r.leaf_index) : ordered_json(nullptr);
    e["purpose"] = r.purpose;
    e["time"] = r.time;
    appendExtra(e, r.extra);
    images.push_back(e);
  }
  j["images"] = images;
  appendExtra(j, m.extra);
  return j;
}

}  // namespace

Result<SessionManifest> parseSessionManifest(const std::string& text, const std::string& origin) {
  JsonReader in(origin);
  const std::optional<json> doc = in.parse(text);
  if (!doc) return in.error();
  in.checkSchema(*doc, "phenoarm.session");
  if (!in.ok()) return in.error();
  const json& j = *doc;
  SessionManifest m;
  m.schema = j["schema"].get<std::string>();
  m.id = in.string(j, "", "id", true);
  m.created = in.string(j, "", "created");
  m.plant = readPlant(in, in.object(j, "", "plant"));
  m.operator_name = in.string(j, "", "operator");
  m.devices = readDevices(in, in.object(j, "", "devices"));
  m.calibration = readCalibration(in, in.object(j, "", "calibration", true));
  m.workspace = readWorkspace(in, in.object(j, "", "workspace"));
  const json& views = in.array(j, "", "views", true);
  for (std::size_t i = 0; i < views.size(); ++i)
    m.views.push_back(readView(in, views[i], JsonReader::at("views", i)));
  const json& images = in.array(j, "", "images");
  for (std::size_t i = 0; i < images.size(); ++i) {
    m.images.push_back(readImage(in, images[i], JsonReader::at("images", i)));
  }
  m.extra = JsonReader::unknownKeys(j, {"schema", "id", "created", "plant", "operator", "devices",
                                        "calibration", "workspace", "views", "images"});
  if (!in.ok()) return in.error();
  return m;
}

std::string serializeSessionManifest(const SessionManifest& manifest) {
  return manifestToJson(manifest).dump(2) + "\n";
}

Result<SessionManifest> readSessionManifest(const fs::path& dir) {
  const fs::path path = dir / kManifestName;
  Result<std::string> text = readWholeFile(path);
  if (!text) {
    Error e = text.error();
    if (e.code == ErrorCode::NotFound) {
      e.message = path.string() + ": not found; is " + dir.string() + " a phenoarm session folder?";
    }
    return e;
  }
  return parseSessionManifest(*text, path.string());
}

Status writeSessionManifest(const fs::path& dir, const SessionManifest& manifest) {
  return writeFileAtomically(dir / kManifestName, serializeSessionManifest(manifest));
}

Result<LoadedSession> loadSession(const fs::path& dir) {
  Result<SessionManifest> manifest = readSessionManifest(dir);
  if (!manifest) return manifest.error();
  LoadedSession session;
  session.dir = dir;
  session.manifest = std::move(*manifest);
  for (std::size_t i = 0; i < session.manifest.views.size(); ++i) {
    Result<Cloud> cloud = readViewPcd(dir / session.manifest.views[i].file);
    if (!cloud) {
      Error e = cloud.error();
      e.message += " (views[" + std::to_string(i) + "] of " + (dir / kManifestName).string() + ")";
      return e;
    }
    session.views.push_back(std::move(*cloud));
  }
  return session;
}

}  // namespace phenoarm::core
