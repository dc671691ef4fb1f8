// SPDX-License-Identifier: GPL-3.0-or-later
// bench-acquisition: where the time of an acquisition goes, per view, against melfa-sim on
// loopback with the simulated ToF camera. Software overhead (pose read-back and storing the
// frame) is printed apart from the simulated motion and the camera's render time.
// With a fault probability it is also the soak run: melfa-sim injects random faults (stall,
// garbage, drop, alarm) and every outcome is checked to be a complete loadable session or a
// consistent .partial folder (incomplete.json listing exactly the view files kept).
// Usage: bench-acquisition [CYCLES] [TIME_SCALE] [FAULT_PROBABILITY]
//        (default 10 acquisitions of the default plan's views, 10x, no faults)
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/pcd_io.h"
#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/acquisition/simulated_station.h"
#include "devices/arm/joint_motion.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "devices/tof/sim_tof_camera.h"

namespace {

using namespace phenoarm;
using namespace phenoarm::devices;
namespace fs = std::filesystem;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

void row(const char* name, const std::vector<double>& seconds) {
  std::printf("  %-34s %9.2f %9.2f %9.2f  ms\n", name, quantile(seconds, 0.5) * 1e3,
              quantile(seconds, 0.9) * 1e3, quantile(seconds, 1.0) * 1e3);
}

/// Empty when the outcome is a complete session or a consistent partial folder; else what is
/// wrong (a lost or corrupted session).
std::string checkOutcome(const AcquisitionResult& r, const fs::path& out, const std::string& id,
                         std::size_t planned_views) {
  std::error_code ec;
  const fs::path final_dir = out / id, partial = out / (id + ".partial");
  if (r.status) {
    auto s = core::loadSession(final_dir);
    if (!s) return "complete session does not load: " + s.error().message;
    if (s->views.size() != planned_views)
      return "complete session has " + std::to_string(s->views.size()) + " views";
    if (fs::exists(partial, ec) || fs::exists(final_dir / kIncompleteMarker, ec))
      return "stale partial data";
    return {};
  }
  if (fs::exists(final_dir, ec)) return "a failed acquisition left " + final_dir.string();
  if (r.folder.empty()) return fs::exists(partial, ec) ? "partial folder not reported" : "";
  if (fs::exists(partial / "session.json", ec)) return "partial folder has a session.json";
  auto text = core::readWholeFile(partial / kIncompleteMarker);
  if (!text) return "partial folder without incomplete.json";
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.contains("manifest")) return "incomplete.json unreadable";
  const auto& views = j["manifest"]["views"];
  if (static_cast<int>(views.size()) != r.views_recorded)
    return "incomplete.json lists the wrong views";
  for (const auto& v : views)
    if (!core::readViewPcd(partial / v["file"].get<std::string>()))
      return "a listed view file is unreadable";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(partial / "views", ec)) files += e.is_regular_file();
  if (files != views.size()) return "view files not listed in incomplete.json";
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const double time_scale = argc > 2 ? std::max(0.1, std::atof(argv[2])) : 10.0;
  const double fault_p = argc > 3 ? std::clamp(std::atof(argv[3]), 0.0, 1.0) : 0.0;
  const StationConfig station = simulatedStationConfig();
  const SimulatedStationWorld world = buildSimulatedStationWorld(acquisitionSceneParams(), {}, 5);

  MelfaSimServerOptions so;
  so.port = 0;
  so.sim.time_scale = time_scale;
  so.sim.servo_on_time_s = 0;
  so.sim.faults.random_fault_probability = fault_p;
  MelfaSimServer server(so);
  if (auto s = server.start(); !s) {
    std::fprintf(stderr, "bench-acquisition: %s\n", s.error().message.c_str());
    return 1;
  }
  MelfaClientOptions co;
  co.port = server.port();
  co.safety = station.safety;
  co.command_timeout = std::chrono::milliseconds(fault_p > 0 ? 300 : 3000);  // stalls fail fast
  MelfaClient arm(co);
  if (auto s = arm.connect(); !s) {
    std::fprintf(stderr, "bench-acquisition: %s\n", s.error().message.c_str());
    return 1;
  }
  SimTofOptions to;
  to.T_flange_tof = station.calibration.T_flange_tof;
  // As the CLI does: the camera renders from the pose the controller reports.
  SimTofCamera camera(
      world.world, [&arm] { return arm.readPose(); }, to);

  const fs::path out =
      fs::temp_directory_path() / ("phenoarm_bench_acq_" + std::to_string(::getpid()));
  std::vector<double> move, motion, latency, settle, pose, capture, write, overhead,
      arrival_to_stored;
  SequencerOptions options;
  options.settle = std::chrono::milliseconds(0);
  int failures = 0, violations = 0, recovered = 0;
  const sim::ViewArc arc;  // the default plan
  for (int c = 0; c < cycles; ++c) {
    const JointVector start = server.joints();
    AcquisitionRequest request;
    request.plant.id = "B" + std::to_string(c);
    request.station = station;
    request.plan = planViewsNearestFirst(station, arc, start);
    core::NullProgress progress;
    request.created_utc = "2026-12-14T10:00:00Z";  // ids differ by plant id
    const AcquisitionResult r = acquireSession(arm, camera, request, out, options, progress);
    const std::string problem = checkOutcome(r, out, "2026-12-14T10-00-00Z_" + request.plant.id,
                                             request.plan.views.size());
    if (!problem.empty()) {
      ++violations;
      std::fprintf(stderr, "cycle %d: LOST OR CORRUPTED: %s\n", c, problem.c_str());
    }
    recovered += r.retries_used > 0 && r.status.ok();
    if (!r.status) {
      ++failures;
      if (fault_p == 0) std::fprintf(stderr, "cycle %d: %s\n", c, r.status.error().message.c_str());
      arm.resetAlarm();  // the operator's reset; a failure here shows in the next cycle
      continue;
    }
    JointVector from = start;
    for (std::size_t i = 0; i < r.timings.size(); ++i) {
      const ViewTiming& t = r.timings[i];
      const JointVector& to_q = *request.plan.views[i].joints;
      // The simulator's own timing of this move (simulated seconds), in real seconds.
      const double sim_motion =
          JointMotion({from, to_q}, co.override_percent).duration() / time_scale;
      from = to_q;
      move.push_back(t.move_s);
      motion.push_back(sim_motion);
      latency.push_back(t.move_s - sim_motion);
      settle.push_back(t.settle_s);
      pose.push_back(t.pose_s);
      capture.push_back(t.capture_s);
      write.push_back(t.write_s);
      overhead.push_back(t.overhead_s());
      arrival_to_stored.push_back(t.pose_s + t.capture_s + t.write_s);
    }
  }
  std::error_code ec;
  fs::remove_all(out, ec);

  std::printf(
      "bench-acquisition: %d acquisitions x %zu views, melfa-sim time scale %.1f, override %d %%, "
      "random fault probability %.3f per command\n",
      cycles, arc.azimuths_deg.size(), time_scale, co.override_percent, fault_p);
  std::printf("  %-34s %9s %9s %9s\n", "per view", "median", "p90", "max");
  row("moveTo (wall)", move);
  row("simulated motion time (real)", motion);
  row("move completion latency", latency);
  row("settle", settle);
  row("pose read-back (2 x PPOSF)", pose);
  row("capture (sim render + PPOSF)", capture);
  row("write view + incomplete.json", write);
  row("software overhead (pose + write)", overhead);
  row("arrival to frame stored", arrival_to_stored);
  std::printf(
      "  failed acquisitions: %d of %d (%d more completed after a retry); lost or corrupted "
      "sessions: %d; faults injected: %d\n",
      failures, cycles, recovered, violations, server.snapshot().random_faults);
  return violations == 0 && (fault_p > 0 || failures == 0) ? 0 : 1;
}
