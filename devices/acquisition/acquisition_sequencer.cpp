// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/acquisition/watched_motion.h"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/pcd_io.h"
#include "core/pose.h"
#include "core/units.h"
#include "core/utc_time.h"

namespace phenoarm::devices {

namespace fs = std::filesystem;
using core::ErrorCode;
using core::makeError;
using Clock = std::chrono::steady_clock;

namespace {


double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// "2026-12-14T10:03:22Z", as the session format's "created".
bool isIsoUtc(const std::string& s) {
  static const char* kPattern = "dddd-dd-ddTdd:dd:ddZ";
  if (s.size() != 20) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char p = kPattern[i];
    if (p == 'd' ? !std::isdigit(static_cast<unsigned char>(s[i])) : s[i] != p) return false;
  }
  return true;
}

/// The session being recorded in its .partial folder.
class PartialSession {
 public:
  PartialSession(fs::path dir, core::SessionManifest manifest, int planned)
      : dir_(std::move(dir)), manifest_(std::move(manifest)), planned_(planned) {}

  const fs::path& dir() const { return dir_; }
  core::SessionManifest& manifest() { return manifest_; }
  const core::SessionManifest& manifest() const { return manifest_; }

  /// incomplete.json: the state, why, and the manifest of what is recorded so far.
  core::Status mark(const std::string& state, const std::string& reason) const {
    nlohmann::ordered_json j;  // in this order, so a person reading it sees the state first
    j["schema"] = "phenoarm.incomplete/1";
    j["state"] = state;
    j["reason"] = reason;
    j["views_planned"] = planned_;
    j["views_recorded"] = manifest_.views.size();
    j["manifest"] = nlohmann::ordered_json::parse(core::serializeSessionManifest(manifest_));
    return core::writeFileAtomically(dir_ / kIncompleteMarker, j.dump(2) + "\n");
  }

 private:
  fs::path dir_;
  core::SessionManifest manifest_;
  int planned_;
};

std::string viewLabel(const PlannedView& v, std::size_t count) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "View %d of %zu (azimuth %.0f deg)", v.index + 1, count,
                v.azimuth_deg);
  return buf;
}

std::string keptNote(const PartialSession& s) {
  const std::size_t n = s.manifest().views.size();
  return " The " + std::to_string(n) + (n == 1 ? " view" : " views") + " recorded so far " +
         (n == 1 ? "is" : "are") + " kept in " + s.dir().string() +
         " (not a session: " + kIncompleteMarker + " there says what is missing).";
}

/// Angle between two rotations, degrees.
double angleDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * core::kDegPerRad;
}

}  // namespace

AcquisitionResult acquireSession(Arm& arm, TofCamera& camera, const AcquisitionRequest& request,
                                 const fs::path& out_root, const SequencerOptions& options,
                                 core::Progress& progress) {
  // A stop requested before this acquisition (the Stop button after the last one) must not
  // cancel it; one requested from here on latches in the driver and cancels the next move.
  arm.clearStop();
  AcquisitionResult result;
  auto fail = [&](core::Error e) {
    result.status = std::move(e);
    return result;
  };

  // Everything that can be checked before the arm moves.
  if (!core::isValidPlantId(request.plant.id))
    return fail(makeError(ErrorCode::InvalidInput, "Plant id \"" + request.plant.id +
                                                       "\" cannot name a session: use 1 to 64 "
                                                       "letters, digits, '.', '_' or '-'."));
  if (request.plan.views.empty())
    return fail(
        makeError(ErrorCode::InvalidInput, "The view plan is empty; plan at least one view."));
  if (!request.plan.allReachable())
    return fail(makeError(ErrorCode::InvalidInput,
                          "The view plan has unreachable views, so nothing was moved:\n" +
                              request.plan.problems() +
                              "Change the distance, elevation or azimuths, or the plant's place."));
  const auto sessionId = [&](const std::string& at) {
    std::string stamp = at;
    for (char& c : stamp)
      if (c == ':') c = '-';
    return stamp + "_" + request.plant.id;
  };
  // The session's folder or its .partial, when one of them exists already.
  const auto existingFolder = [&](const std::string& id) -> std::optional<fs::path> {
    std::error_code e;
    for (const fs::path& p : {out_root / id, out_root / (id + ".partial")})
      if (fs::exists(p, e)) return p;
    return std::nullopt;
  };
  std::string created = request.created_utc.empty() ? core::utcNow(false) : request.created_utc;
  // The id has the time in seconds and a folder is never overwritten: a plant scanned again
  // within the same second (after a cancelled scan, say) takes the next second.
  for (int wait = 0; request.created_utc.empty() && existingFolder(sessionId(created)) && wait < 30; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    created = core::utcNow(false);
  }
  if (!isIsoUtc(created))
    return fail(
        makeError(ErrorCode::InvalidInput,
                  "Creation time \"" + created + "\" is not ISO 8601 UTC (YYYY-MM-DDThh:mm:ssZ)."));

  core::SessionManifest manifest;
  manifest.created = created;
  manifest.id = sessionId(created);
  manifest.plant = request.plant;
  manifest.operator_name = request.operator_name;
  manifest.devices["arm"] = request.arm_info;
  manifest.devices["tof"] = camera.deviceInfo();
  manifest.calibration = request.station.calibration;
  manifest.workspace = request.station.workspace;

  const fs::path final_dir = out_root / manifest.id;
  const fs::path partial_dir = out_root / (manifest.id + ".partial");
  if (const auto existing = existingFolder(manifest.id))
    return fail(makeError(ErrorCode::InvalidInput,
                          existing->string() + " already exists; it is never overwritten. Give another "
                                               "creation time, or choose another output folder."));
  std::error_code ec;
  if (auto s = camera.open(); !s)
    return fail(makeError(s.error().code, "The ToF camera did not open: " + s.error().message));
  fs::create_directories(partial_dir / "views", ec);
  if (!ec && request.truth) fs::create_directories(partial_dir / "truth", ec);
  if (ec)
    return fail(makeError(ErrorCode::Io, "Cannot create " + partial_dir.string() + ": " +
                                             ec.message() + "; check the output folder."));
  result.folder = partial_dir;
  const std::size_t count = request.plan.views.size();
  PartialSession session(partial_dir, std::move(manifest), static_cast<int>(count));
  if (auto s = session.mark("in progress", "acquisition running"); !s) return fail(s.error());

  // From here on every failure keeps the folder and says so.
  auto stopWith = [&](const std::string& state, core::Error e) {
    result.views_recorded = static_cast<int>(session.manifest().views.size());
    if (result.views_recorded == 0) {
      // Nothing to keep: an empty folder would only look like lost data.
      fs::remove_all(partial_dir, ec);
      result.folder.clear();
      e.message += " No view was recorded, so no folder was kept.";
      return fail(std::move(e));
    }
    e.message += keptNote(session);
    session.mark(state, e.message);  // best effort: the error below is the report
    return fail(std::move(e));
  };
  auto cancelled = [&](const std::string& where) {
    return stopWith("cancelled",
                    makeError(ErrorCode::Cancelled, "Acquisition cancelled " + where + "."));
  };

  for (std::size_t i = 0; i < count; ++i) {
    const PlannedView& view = request.plan.views[i];
    const std::string label = viewLabel(view, count);
    auto report = [&](double within, const std::string& step) {
      progress.report((static_cast<double>(i) + within) / static_cast<double>(count),
                      label + ": " + step);
    };
    if (progress.cancelled()) return cancelled("before " + label);
    ViewTiming timing;

    // Move (retried after a lost or silent connection), wait, settle.
    report(0.0, "moving");
    MoveOptions move;
    move.configuration = view.configuration;
    auto t0 = Clock::now();
    core::Status moved = watchedMove(arm, view.T_base_flange, move, progress);
    for (int attempt = 0; !moved && isRetryableArmError(moved.error().code) && attempt < options.retries &&
                          !progress.cancelled();
         ++attempt) {
      ++result.retries_used;
      report(0.0, "moving again after: " + moved.error().message);
      moved = watchedMove(arm, view.T_base_flange, move, progress);
    }
    timing.move_s = secondsSince(t0);
    if (!moved) {
      if (moved.error().code == ErrorCode::Cancelled || progress.cancelled())
        return cancelled("while moving to " + label + " (" + moved.error().message + ")");
      return stopWith("failed", makeError(moved.error().code,
                                          label + ": the move failed: " + moved.error().message));
    }
    if (progress.cancelled()) return cancelled("at " + label);
    report(0.4, "settling");
    t0 = Clock::now();
    if (!settleUnlessCancelled(options.settle, progress)) return cancelled("while settling at " + label);
    timing.settle_s = secondsSince(t0);

    // The reached pose, the frame, and the pose again: the arm must not move in between.
    report(0.5, "capturing");
    t0 = Clock::now();
    auto before = arm.readPose();
    timing.pose_s += secondsSince(t0);
    if (!before)
      return stopWith("failed",
                      makeError(before.error().code, label + ": reading the reached pose failed: " +
                                                         before.error().message));
    t0 = Clock::now();
    auto frame = camera.capture();
    for (int attempt = 0; !frame && isRetryableArmError(frame.error().code) && attempt < options.retries;
         ++attempt) {
      ++result.retries_used;
      frame = camera.capture();
    }
    timing.capture_s = secondsSince(t0);
    if (!frame)
      return stopWith("failed", makeError(frame.error().code, label + ": the ToF capture failed: " +
                                                                  frame.error().message));
    t0 = Clock::now();
    auto after = arm.readPose();
    timing.pose_s += secondsSince(t0);
    if (!after)
      return stopWith("failed", makeError(after.error().code,
                                          label + ": reading the pose after the capture failed: " +
                                              after.error().message));
    const double moved_mm = (after->translation() - before->translation()).norm() * core::kMmPerM;
    const double turned_deg = angleDeg(*before, *after);
    if (moved_mm > options.pose_tolerance_mm || turned_deg > options.pose_tolerance_deg) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "%s: the arm moved %.2f mm / %.2f deg during the capture, so the frame has no "
                    "single pose; check that nothing else drives the arm, then acquire again.",
                    label.c_str(), moved_mm, turned_deg);
      return stopWith("failed", makeError(ErrorCode::Device, buf));
    }

    // Store the view, then record it in incomplete.json before going on.
    report(0.8, "writing");
    t0 = Clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "view_%02zu", i);
    core::ViewRecord record;
    record.file = std::string("views/") + name + ".pcd";
    record.T_base_flange = *before;
    record.controller_pose = core::formatControllerPoseString(core::controllerFromPose(*before));
    record.time = core::utcNow(true);
    record.extra["azimuth_deg"] = view.azimuth_deg;
    if (auto s = core::writeViewPcd(partial_dir / record.file, frame->cloud); !s)
      return stopWith("failed", makeError(s.error().code, label + ": " + s.error().message));
    if (request.truth && frame->labels) {
      if (auto s = core::writeLabelPcd(partial_dir / "truth" / (std::string(name) + "_labels.pcd"),
                                       *frame->labels);
          !s)
        return stopWith("failed", makeError(s.error().code, label + ": " + s.error().message));
    }
    session.manifest().views.push_back(record);
    if (auto s = session.mark("in progress", "acquisition running"); !s)
      return stopWith("failed", makeError(s.error().code, label + ": " + s.error().message));
    timing.write_s = secondsSince(t0);
    result.timings.push_back(timing);
    result.views_recorded = static_cast<int>(session.manifest().views.size());
  }

  // Close the session: truth, session.json, then the rename that makes it complete.
  progress.report(1.0, "writing session.json");
  if (request.truth)
    if (auto s = core::writeTruth(partial_dir, *request.truth); !s)
      return stopWith("failed", s.error());
  if (auto s = core::writeSessionManifest(partial_dir, session.manifest()); !s)
    return stopWith("failed", s.error());
  fs::remove(partial_dir / kIncompleteMarker, ec);
  fs::rename(partial_dir, final_dir, ec);
  if (ec) {
    // Every view and session.json are written; only the name still says .partial.
    core::Error e = makeError(ErrorCode::Io, "Cannot rename " + partial_dir.string() + " to " +
                                                 final_dir.string() + ": " + ec.message() +
                                                 "; every view and session.json are written, "
                                                 "rename the folder by hand.");
    session.mark("complete, not renamed", e.message);
    return fail(std::move(e));
  }
  result.folder = final_dir;
  result.complete = true;
  progress.report(1.0, "done");
  return result;
}

}  // namespace phenoarm::devices
