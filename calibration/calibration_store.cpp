// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/calibration_store.h"

#include "core/thesis_mountings.h"

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/json_reader.h"

namespace phenoarm::calib {

using core::JsonReader;
using nlohmann::json;
using nlohmann::ordered_json;


CalibrationSet dimensionMethodDefaults() {
  CalibrationSet c;
  c.tof.T_flange_sensor = core::thesisFlangeTof();
  c.dslr.T_flange_sensor = core::thesisFlangeDslr();
  for (MountingCalibration* m : {&c.tof, &c.dslr, &c.gripper}) {
    m->method = "dimension";
    m->date = "2014-01-01";  // the thesis's bracket drawing; no exact date is known
  }
  return c;
}

namespace {

ordered_json residualsToJson(const std::map<std::string, double>& r) {
  ordered_json j = ordered_json::object();
  for (const auto& [k, v] : r) j[k] = v;
  return j;
}

std::map<std::string, double> readResiduals(JsonReader& in, const json& obj,
                                            const std::string& path) {
  std::map<std::string, double> out;
  const json& r = in.object(obj, path, "residuals");
  const std::string rp = JsonReader::join(path, "residuals");
  for (auto it = r.begin(); it != r.end(); ++it)
    out[it.key()] = in.number(r, rp, it.key().c_str(), true);
  return out;
}

ordered_json mountingToJson(const MountingCalibration& m) {
  return {{"T_flange_sensor", core::poseToJson(m.T_flange_sensor)},
          {"method", m.method},
          {"date", m.date},
          {"residuals", residualsToJson(m.residuals)}};
}

bool validMethod(const std::string& method) {
  return method == "dimension" || (method.rfind("hand_eye_", 0) == 0 && method.size() > 9);
}

MountingCalibration readMounting(JsonReader& in, const json& doc, const char* key) {
  MountingCalibration m;
  const json& j = in.object(doc, "", key, true);
  const std::string p = key;
  m.T_flange_sensor = in.pose(j, p, "T_flange_sensor", true);
  m.method = in.string(j, p, "method", true);
  if (in.ok() && !validMethod(m.method)) {
    in.fail(JsonReader::join(p, "method"),
            "unknown method \"" + m.method + "\", expected \"dimension\" or \"hand_eye_<method>\"");
  }
  m.date = in.string(j, p, "date", true);
  m.residuals = readResiduals(in, j, p);
  return m;
}

}  // namespace

std::string serializeCalibration(const CalibrationSet& c) {
  const DslrIntrinsics& k = c.dslr_intrinsics;
  ordered_json intr = {{"width", k.width},
                       {"height", k.height},
                       {"fx", k.fx},
                       {"fy", k.fy},
                       {"cx", k.cx},
                       {"cy", k.cy},
                       {"distortion", k.distortion},
                       {"method", k.method},
                       {"date", k.date},
                       {"residuals", residualsToJson(k.residuals)}};
  ordered_json doc = {{"schema", kCalibrationSchema},
                      {"units", "metres; transforms are 16 row-major numbers, T_flange_sensor"},
                      {"tof", mountingToJson(c.tof)},
                      {"dslr", mountingToJson(c.dslr)},
                      {"gripper", mountingToJson(c.gripper)},
                      {"dslr_intrinsics", intr}};
  return doc.dump(2) + "\n";
}

core::Result<CalibrationSet> parseCalibration(const std::string& text, const std::string& origin) {
  JsonReader in(origin);
  const std::optional<json> doc = in.parse(text);
  if (!doc) return in.error();
  in.checkSchema(*doc, "phenoarm.calibration");
  if (!in.ok()) return in.error();
  CalibrationSet c;
  c.tof = readMounting(in, *doc, "tof");
  c.dslr = readMounting(in, *doc, "dslr");
  c.gripper = readMounting(in, *doc, "gripper");
  const json& k = in.object(*doc, "", "dslr_intrinsics", true);
  const std::string p = "dslr_intrinsics";
  DslrIntrinsics& d = c.dslr_intrinsics;
  d.width = in.integer(k, p, "width", true).value_or(0);
  d.height = in.integer(k, p, "height", true).value_or(0);
  d.fx = in.number(k, p, "fx", true);
  d.fy = in.number(k, p, "fy", true);
  d.cx = in.number(k, p, "cx", true);
  d.cy = in.number(k, p, "cy", true);
  const std::vector<double> dist = in.numbers(k, p, "distortion");
  if (in.ok() && dist.size() != 5) {
    in.fail(JsonReader::join(p, "distortion"),
            "expected 5 numbers k1 k2 p1 p2 k3, found " + std::to_string(dist.size()));
  }
  for (std::size_t i = 0; i < dist.size() && i < 5; ++i) d.distortion[i] = dist[i];
  d.method = in.string(k, p, "method", true);
  d.date = in.string(k, p, "date", true);
  d.residuals = readResiduals(in, k, p);
  if (in.ok() && (d.width < 0 || d.height < 0 || d.fx < 0 || d.fy < 0)) {
    in.fail(p, "width, height, fx and fy must not be negative");
  }
  if (!in.ok()) return in.error();
  return c;
}

core::Result<CalibrationSet> readCalibrationFile(const std::filesystem::path& path) {
  core::Result<std::string> text = core::readWholeFile(path);
  if (!text) return text.error();
  return parseCalibration(*text, path.string());
}

core::Status writeCalibrationFile(const std::filesystem::path& path, const CalibrationSet& c) {
  return core::writeFileAtomically(path, serializeCalibration(c));
}

core::CalibrationInfo toSessionCalibration(const CalibrationSet& c, const std::string& source) {
  core::CalibrationInfo info;
  info.T_flange_tof = c.tof.T_flange_sensor;
  info.T_flange_dslr = c.dslr.T_flange_sensor;
  info.T_flange_gripper = c.gripper.T_flange_sensor;
  info.tof_intrinsics.width = 176;  // SR4000; it delivers points, so no pinhole model
  info.tof_intrinsics.height = 144;
  const DslrIntrinsics& k = c.dslr_intrinsics;
  info.dslr_intrinsics.width = k.width;
  info.dslr_intrinsics.height = k.height;
  info.dslr_intrinsics.fx = k.fx;
  info.dslr_intrinsics.fy = k.fy;
  info.dslr_intrinsics.cx = k.cx;
  info.dslr_intrinsics.cy = k.cy;
  info.dslr_intrinsics.distortion.assign(k.distortion.begin(), k.distortion.end());
  info.source = source;
  return info;
}

}  // namespace phenoarm::calib
