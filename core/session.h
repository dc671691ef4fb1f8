// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.h"
#include "core/types.h"

namespace phenoarm::core {

/// Schema string of session.json this code writes; readers accept version 1.
inline constexpr const char* kSessionSchema = "phenoarm.session/1";

/// The plant a session belongs to.
struct PlantInfo {
  std::string id;
  std::string batch;
  std::string treatment;
  std::optional<int> days_after_inoculation;
  std::string notes;
  nlohmann::json extra = nlohmann::json::object();  ///< unknown keys of this object, preserved
};

/// One device entry of the manifest ("arm", "tof", "dslr"): free-form string fields. A value
/// that is not a string in the file is kept as its JSON text (so it is rewritten as a string).
using DeviceInfo = std::map<std::string, std::string>;

/// Pinhole intrinsics; all zero for a sensor that delivers 3D points directly.
struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  ///< k1 k2 p1 p2 k3 (DSLR only; empty for the ToF camera)
  nlohmann::json extra = nlohmann::json::object();  ///< unknown keys of this object, preserved
};

/// The calibration in force when the session was recorded.
struct CalibrationInfo {
  Pose T_flange_tof = Pose::Identity();
  Pose T_flange_dslr = Pose::Identity();
  Pose T_flange_gripper = Pose::Identity();
  Intrinsics tof_intrinsics;
  Intrinsics dslr_intrinsics;
  std::string source;
  nlohmann::json extra = nlohmann::json::object();  ///< unknown keys of this object, preserved
};

/// The working volume: table height and an axis-aligned crop box in the base frame (metres).
struct Workspace {
  double table_height_m = 0.0;
  Eigen::Vector3d crop_min_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d crop_max_base = Eigen::Vector3d::Zero();
  nlohmann::json extra = nlohmann::json::object();  ///< unknown keys of this object, preserved
};

/// One recorded depth view.
struct ViewRecord {
  std::string file;  ///< relative to the session folder, e.g. "views/view_00.pcd"
  Pose T_base_flange = Pose::Identity();
  std::string controller_pose;  ///< as the controller reported it
  std::string time;             ///< ISO 8601 UTC with milliseconds, kept verbatim
  nlohmann::json extra = nlohmann::json::object();  ///< unknown keys of this object, preserved
};

/// One recorded colour image.
struct ImageRecord {
  std::string file;
  Pose T_base_flange = Pose::Identity();
  std::optional<int> leaf_index;
  std::string purpose;
  std::string time;                                 ///< kept verbatim
  nlohmann::json extra = nlohmann::json::object();  ///< unknown keys of this object, preserved
};

/// True when `id` can name a session folder: 1 to 64 ASCII letters, digits, '.', '_' or '-',
/// and not "." or ".." (it must survive every file system and the CSV export unchanged).
bool isValidPlantId(const std::string& id);

/// The manifest, session.json. Unknown keys read from a file are kept in the `extra` member of
/// the object they were found in (top level, plant, calibration, its intrinsics, workspace, each
/// view and image) and written back unchanged; unknown device entries and fields are kept in
/// `devices`. Required when read: schema, id, calibration.T_flange_tof, views (each with file
/// and T_base_flange); every other field may be absent and then takes the default shown here
/// (a missing T_flange_dslr / T_flange_gripper reads as identity).
struct SessionManifest {
  std::string schema = kSessionSchema;
  std::string id;
  std::string created;
  PlantInfo plant;
  std::string operator_name;  ///< "operator" in the file
  std::map<std::string, DeviceInfo> devices;
  CalibrationInfo calibration;
  Workspace workspace;
  std::vector<ViewRecord> views;
  std::vector<ImageRecord> images;
  nlohmann::json extra = nlohmann::json::object();  ///< unknown top-level keys, preserved
};

/// Parses and validates session.json text; `origin` names the file in error messages.
/// Fails with InvalidInput naming the JSON path and problem (malformed JSON, missing schema,
/// wrong type, non-rigid transform, absolute or empty view file), or Unsupported for a schema
/// version newer than 1. Transform numbers are kept as written, not re-orthonormalised.
Result<SessionManifest> parseSessionManifest(const std::string& text, const std::string& origin);

/// The manifest as JSON text (pretty-printed, keys in the spec's order), unknown keys
/// included; always writes `kSessionSchema` whatever `manifest.schema` holds.
std::string serializeSessionManifest(const SessionManifest& manifest);

/// Reads `<dir>/session.json`. Fails with NotFound when it is absent, else as
/// parseSessionManifest, the message naming the file and the problem.
Result<SessionManifest> readSessionManifest(const std::filesystem::path& dir);

/// Writes `<dir>/session.json` atomically (temporary file in the same folder, then rename).
Status writeSessionManifest(const std::filesystem::path& dir, const SessionManifest& manifest);

/// A session loaded with its view clouds (camera frame, as recorded).
struct LoadedSession {
  std::filesystem::path dir;
  SessionManifest manifest;
  std::vector<Cloud> views;  ///< same order as manifest.views
};

/// Reads the manifest and every view file; fails if any view file is missing (NotFound) or
/// malformed (InvalidInput), naming the file and its index in `views`.
Result<LoadedSession> loadSession(const std::filesystem::path& dir);

}  // namespace phenoarm::core
