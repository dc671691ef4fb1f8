// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Core>

#include "core/result.h"
#include "core/session.h"
#include "core/types.h"

namespace phenoarm::calib {

/// Schema string of the calibration file this code writes; readers accept version 1.
inline constexpr const char* kCalibrationSchema = "phenoarm.calibration/1";

/// One sensor's mounting on the flange and how it was obtained.
struct MountingCalibration {
  core::Pose T_flange_sensor = core::Pose::Identity();  ///< metres
  /// "dimension" (from the bracket drawing) or "hand_eye_<opencv method>", e.g. "hand_eye_park".
  std::string method = "dimension";
  std::string date;  ///< ISO 8601, e.g. "2026-12-17" or a full UTC time
  /// Named residuals, e.g. "loo_translation_rms_mm", "loo_rotation_rms_deg"; empty for the
  /// dimension method, which has none.
  std::map<std::string, double> residuals;
};

/// Pinhole intrinsics of the DSLR with OpenCV's five distortion coefficients.
struct DslrIntrinsics {
  int width = 0, height = 0;              ///< image size in pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pixels
  std::array<double, 5> distortion{};     ///< k1 k2 p1 p2 k3
  std::string method = "none";            ///< "none" (not calibrated) or "calibrate_camera"
  std::string date;
  std::map<std::string, double> residuals;  ///< e.g. "reprojection_rms_px"
};

/// The calibration in force: every sensor's mounting plus the DSLR intrinsics.
struct CalibrationSet {
  MountingCalibration tof;
  MountingCalibration dslr;
  MountingCalibration gripper;
  DslrIntrinsics dslr_intrinsics;
};

/// The thesis's dimension-method values (issue 6): ToF rotation rows [-0.9998 0.0174 -0.0006;
/// -0.0175 -0.9992 0.0349; 0 0.0349 0.9994], translation [-30.69 -69.03 120.96] mm; DSLR
/// diag(-1,-1,1), [5.213 11.129 106.025] mm; gripper identity (the thesis gives no drawing value).
/// The printed ToF rotation is rounded to four decimals and not exactly orthonormal (its columns
/// are off by up to ~1e-3), so it is replaced by its nearest rotation (core/thesis_mountings.h).
/// DSLR intrinsics are left uncalibrated (method "none").
CalibrationSet dimensionMethodDefaults();

/// Parses calibration JSON text; `origin` names the file in messages. Fails with InvalidInput
/// naming the JSON path (malformed JSON, missing or mistyped field, non-rigid transform) or
/// Unsupported for a schema version newer than 1 ("update phenoarm").
core::Result<CalibrationSet> parseCalibration(const std::string& text, const std::string& origin);

/// The calibration as pretty-printed JSON with schema kCalibrationSchema.
std::string serializeCalibration(const CalibrationSet& calibration);

/// Reads and parses a calibration file (NotFound / Io / InvalidInput / Unsupported).
core::Result<CalibrationSet> readCalibrationFile(const std::filesystem::path& path);

/// Writes a calibration file atomically (Io on failure).
core::Status writeCalibrationFile(const std::filesystem::path& path,
                                  const CalibrationSet& calibration);

/// The calibration as a session manifest copies it (core::CalibrationInfo); `source` says
/// which file and methods it came from. The ToF intrinsics stay zero (the SR4000 delivers points).
core::CalibrationInfo toSessionCalibration(const CalibrationSet& calibration,
                                           const std::string& source);

}  // namespace phenoarm::calib
