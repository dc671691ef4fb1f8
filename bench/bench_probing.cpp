// SPDX-License-Identifier: GPL-3.0-or-later
// bench-probing: the leaf-probing error, against the thesis's 12 mm across / 23 mm along the
// midrib. For each simulated plant: a noisy ToF session is simulated and processed by the
// pipeline; each collared leaf the pipeline found (matched to its truth leaf) gets a leaf
// target frame and a gripper probe plan; reachable probes run on melfa-sim (in process, on
// loopback) through MelfaClient, and the TCP the arm reached is read back from the
// controller. Errors are measured against the TRUE leaf centre (midpoint by arc length of the
// true midrib) in the true leaf's axes: along the midrib (its tangent there), along the true
// surface normal (the leaf mesh's around the centre) and across (normal x tangent).
// The reached error = the pipeline's target error + the arm's: melfa-sim is an exact RV-3SD
// apart from its number format (0.01 mm, 0.01 deg), so the arm adds only that rounding; a
// real arm adds its repeatability, calibration and gripper mounting errors on top.
// The pot stands at --pot-x (default 0.45 m) on a table at --table-z (default -0.20 m) instead
// of the scan station's 0.8 m and -0.40 m: there, with a 150 mm gripper, the wrist would stand
// >= 0.6 m from J2 (reach 0.547 m), and the lowest leaves lie 0.58 m below J2 before the tool
// is added. The views are planned around the pot, so the target error does not depend on
// where the pot stands (only the table and wall behind it move).
// Usage: bench-probing [--plants N] [--seed S] [--pot-x M] [--table-z M] [--time-scale X]
//        [--verbose 1]   (default 24 plants from seed 1, melfa-sim 100x)
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench/leaf_centre_truth.h"
#include "bench/simulated_plant.h"
#include "core/pipeline.h"
#include "core/trait_evaluation.h"
#include "devices/acquisition/gripper_probe.h"
#include "devices/acquisition/gripper_probe_execution.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "devices/sim/maize_plant.h"

namespace {

using namespace phenoarm;
using namespace phenoarm::devices;
namespace fs = std::filesystem;
using bench::Components;
using bench::printTable;
using bench::quantile;

struct Options {
  int plants = 24;
  int seed = 1;
  double pot_x = 0.45;
  double table_z = -0.20;
  double time_scale = 100;
  bool verbose = false;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--plants")) o.plants = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) o.seed = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--pot-x")) o.pot_x = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--table-z")) o.table_z = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--time-scale")) o.time_scale = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--verbose")) o.verbose = std::atoi(argv[i + 1]) != 0;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parseOptions(argc, argv);
  const fs::path dir =
      fs::temp_directory_path() / ("phenoarm_bench_probing_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  core::NullProgress quiet;

  sim::SimulatedSessionParams params;
  params.scene.pot_center_xy = Eigen::Vector2d(opt.pot_x, 0.0);
  params.scene.table_height_m = opt.table_z;
  const StationConfig station = simulatedStationConfig(params.scene);

  MelfaSimServerOptions so;
  so.port = 0;
  so.sim.time_scale = opt.time_scale;
  so.sim.servo_on_time_s = 0;
  MelfaSimServer server(so);
  if (auto s = server.start(); !s) {
    std::fprintf(stderr, "melfa-sim: %s\n", s.error().message.c_str());
    return 1;
  }

  Components target_err, reached_err;
  std::vector<double> arm_err_mm;  // reached TCP vs planned target
  std::map<std::string, int> refusals;
  int truth_collared = 0, matched = 0, no_frame = 0, probed = 0, arm_failures = 0;
  std::map<double, int> probes_by_tilt;  // tilt of the approach from the normal, deg
  int probes_underside = 0;
  for (int i = 0; i < opt.plants; ++i) {
    const auto seed = static_cast<std::uint64_t>(opt.seed + i);
    auto plant = bench::simulatePlant(params, seed, dir);
    if (!plant) {
      std::fprintf(stderr, "simulation failed: %s\n", plant.error().message.c_str());
      return 1;
    }
    const sim::MaizePlant truth_plant = bench::regeneratePlant(params, seed, station);

    auto out = core::runPipeline(plant->session, core::PipelineParams{}, quiet);
    if (!out) return 1;
    const core::PlantTraits& measured = out->traits.traits;
    const core::PlantEvaluation ev = core::evaluatePlant(measured, plant->truth);
    const int whorl_index = static_cast<int>(plant->truth.leaves.size());
    truth_collared += whorl_index - 1;

    // The probe's arm: the driver checks targets against the probe's safety config.
    GripperProbeOptions po;
    po.keep_out = probeKeepOut(station, measured);
    MelfaClientOptions co;
    co.port = server.port();
    co.override_percent = 30;
    co.safety = probeSafetyConfig(station, po);
    MelfaClient arm(co);
    if (auto c = arm.connect(); !c) {
      std::fprintf(stderr, "connect: %s\n", c.error().message.c_str());
      return 1;
    }
    for (const core::LeafMatch& m : ev.matches) {
      if (m.truth_index == whorl_index) continue;  // the rolled whorl leaf is not probed
      const core::LeafTruth& tl = plant->truth.leaves[static_cast<std::size_t>(m.truth_index - 1)];
      const core::LeafTraits* ml = nullptr;
      for (const auto& l : measured.leaves)
        if (l.index == m.measured_index) ml = &l;
      if (!ml || ml->whorl) continue;
      const auto axes = bench::trueAxes(tl, truth_plant.mesh);
      if (!axes) continue;
      ++matched;
      auto frame = leafTargetFrame(*ml);
      if (!frame) {
        if (opt.verbose)
          std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(seed),
                       frame.error().message.c_str());
        ++no_frame;
        continue;
      }
      target_err.add(frame->center() - axes->centre, *axes);

      auto joints = arm.readJoints();
      if (!joints) return 1;
      const GripperProbePlan plan = planGripperProbe(station, *frame, ml->index, *joints, po);
      if (!plan.reachable()) {
        const std::string& r = plan.reason;
        const char* step =
            r.find("joint path") != std::string::npos          ? "on the joint path"
            : r.find("straight approach") != std::string::npos ? "on the straight approach"
            : r.find("straight retreat") != std::string::npos  ? "on the straight retreat"
                                                               : "at the approach pose";
        ++refusals[std::string(viewProblemName(plan.problem)) + " " + step];
        if (opt.verbose)
          std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(seed), r.c_str());
        continue;
      }
      core::NullProgress none;
      auto run = executeGripperProbe(arm, plan, none);
      if (!run) {
        ++arm_failures;
        std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(seed),
                     run.error().message.c_str());
        if (opt.verbose && plan.touch_joints) {
          std::fprintf(stderr, "  planned touch joints (deg):");
          for (double q : *plan.touch_joints)
            std::fprintf(stderr, " %.3f", q * 180 / 3.141592653589793);
          std::fprintf(stderr, "\n");
        }
        arm.resetAlarm();
        continue;
      }
      ++probed;
      ++probes_by_tilt[plan.tilt_deg];
      probes_underside += plan.underside;
      reached_err.add(run->T_base_gripper_reached.translation() - axes->centre, *axes);
      arm_err_mm.push_back(
          (run->T_base_gripper_reached.translation() - plan.T_base_gripper.translation()).norm() *
          1e3);
    }
    arm.shutdown();
    std::fprintf(stderr, "plant %d/%d (seed %llu) done: %d leaves probed so far\n", i + 1,
                 opt.plants, static_cast<unsigned long long>(seed), probed);
  }
  fs::remove_all(dir);

  std::printf(
      "leaf probing over %d simulated plants (V2..V5, seeds %d..%d), pot at x = %.2f m on a "
      "table at z = %.2f m\n",
      opt.plants, opt.seed, opt.seed + opt.plants - 1, opt.pot_x, opt.table_z);
  std::printf("collared truth leaves %d, matched by the pipeline %d, without a target frame %d\n",
              truth_collared, matched, no_frame);
  std::printf("probes: %d run on melfa-sim, %d refused by the planner, %d failed on the arm\n",
              probed, static_cast<int>(target_err.total.size()) - probed - arm_failures,
              arm_failures);
  for (const auto& [tilt, n] : probes_by_tilt)
    std::printf("  probed with the approach tilted %2.0f deg from the normal: %d\n", tilt, n);
  std::printf("  probed from the leaf's underside: %d\n", probes_underside);
  for (const auto& [why, n] : refusals) std::printf("  refused: %-34s %d\n", why.c_str(), n);
  std::printf("\n");
  printTable("pipeline target (leaf centre frame) vs the true leaf centre, every matched leaf",
             target_err);
  std::printf("\n");
  printTable(
      "TCP reached by the arm (read back from melfa-sim) vs the true leaf centre, probed leaves",
      reached_err);
  std::printf("  arm's own share (reached TCP vs planned target): median %.3f mm, max %.3f mm\n",
              quantile(arm_err_mm, 0.5), quantile(arm_err_mm, 1.0));
  std::printf(
      "\nThe reached error = the pipeline's target error (ToF noise, segmentation, skeleton, "
      "normal) + the arm's; the simulated arm is exact apart from the controller's number "
      "format (0.01 mm, 0.01 deg). A real arm adds repeatability, hand-eye calibration and "
      "gripper-mounting error. Missed leaves (not found by the pipeline) cannot be probed "
      "and are counted above, not in the errors.\n");
  return 0;
}
