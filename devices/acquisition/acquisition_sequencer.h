// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/result.h"
#include "core/session.h"
#include "core/truth.h"
#include "devices/acquisition/station_config.h"
#include "devices/acquisition/view_planner.h"
#include "devices/arm/arm.h"
#include "devices/tof/tof_camera.h"

/// Runs a planned acquisition on the devices and writes the session.
namespace phenoarm::devices {

/// What to acquire.
struct AcquisitionRequest {
  core::PlantInfo plant;  ///< plant.id names the session; letters, digits, '.', '_', '-'
  std::string operator_name;
  StationConfig station;  ///< calibration and workspace go into session.json
  ViewPlan plan;          ///< every view must be reachable
  /// The "arm" entry of session.json (model, controller, backend, address); the "tof" entry
  /// comes from the camera.
  core::DeviceInfo arm_info{{"model", "RV-3SD"}, {"controller", "CR1D"}};
  /// Written to truth/ with the cameras' label images (simulated plants only).
  std::optional<core::PlantTruth> truth;
  /// Creation time, ISO 8601 UTC ("2026-12-14T10:03:22Z"); empty: now, or the first later
  /// second whose session id is free (a rescan right after a cancelled scan). The session id
  /// is made from it and the plant id.
  std::string created_utc;
};

/// How the sequencer behaves.
struct SequencerOptions {
  /// Wait after the arm reports standstill before capturing (vibration dies down).
  std::chrono::milliseconds settle{200};
  /// A move or capture that fails with Timeout, Io or Protocol (a silent or lost connection,
  /// an undecodable reply: the driver closed the connection) is tried again this many times
  /// (the driver reconnects). Controller alarms (Device), refused targets and cancellation are
  /// never retried: an alarm needs its cause removed first.
  int retries = 1;
  /// The pose read back after the capture may differ from the one before by this much, else
  /// the arm moved during the capture and the view is refused.
  double pose_tolerance_mm = 0.1;
  double pose_tolerance_deg = 0.1;
};

/// Where the time of one view went, wall-clock seconds.
struct ViewTiming {
  double move_s = 0;  ///< Arm::moveTo, command to standstill (includes any retry)
  double settle_s = 0;
  double pose_s = 0;     ///< reading the reached pose, before and after the capture
  double capture_s = 0;  ///< TofCamera::capture (a simulated camera renders here)
  double write_s = 0;    ///< view (and label) files and the progress record
  /// Software overhead from standstill to the frame stored, without settle and capture.
  double overhead_s() const { return pose_s + write_s; }
};

/// The outcome of an acquisition. On success `folder` is the complete session; on failure it
/// is the `<id>.partial` folder that keeps every view recorded so far, with no session.json
/// but an incomplete.json saying what is missing and why (empty when nothing was created).
struct AcquisitionResult {
  core::Status status = core::Ok{};
  std::filesystem::path folder;
  bool complete = false;
  int views_recorded = 0;
  int retries_used = 0;
  std::vector<ViewTiming> timings;  ///< one per recorded view
};

/// Name of the file that marks a `.partial` folder as an interrupted acquisition.
inline constexpr const char* kIncompleteMarker = "incomplete.json";

/// For each planned view: move (with the planned configuration), wait for standstill, settle,
/// read the reached pose, capture, read the pose again, write views/view_NN.pcd; then
/// session.json with the poses read back from the controller (never the commanded ones), and
/// rename `<out_root>/<id>.partial` to `<out_root>/<id>`. incomplete.json in the .partial
/// folder is rewritten after every view, so even a crash loses no recorded view or pose.
/// Cancellation (progress.cancelled()) is checked between steps and, from a helper thread
/// every 10 ms while a move runs, stops the move through Arm::requestStop(); so cancelled()
/// must be thread-safe (core::CancelFlag is). It starts with Arm::clearStop(), so a stop
/// requested before the call does not cancel it; Arm::requestStop() from anywhere during the
/// call (e.g. while a frame is captured) cancels it at its next move (after the last move
/// the session is finished: nothing moves any more). Failures: InvalidInput for a bad request
/// (unreachable plan, bad plant id, existing session folder) before anything moves; the device's
/// error, with the view and step named and where the partial data is, after. The arm must be
/// connected; `arm` and `camera` are used from the calling thread only.
AcquisitionResult acquireSession(Arm& arm, TofCamera& camera, const AcquisitionRequest& request,
                                 const std::filesystem::path& out_root,
                                 const SequencerOptions& options, core::Progress& progress);

}  // namespace phenoarm::devices
