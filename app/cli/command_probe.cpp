// SPDX-License-Identifier: GPL-3.0-or-later
// phenoarm-cli probe: brings the gripper to one leaf centre of a processed session.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/ctrl_c.h"
#include "calibration/calibration_store.h"
#include "devices/acquisition/gripper_probe.h"
#include "devices/acquisition/gripper_probe_execution.h"
#include "devices/acquisition/leaf_probe_setup.h"
#include "devices/arm/arm_address.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_controller_sim.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli probe SESSION_DIR --leaf N [--arm HOST[:PORT]] [--plan-only]\n"
    "                          [--approach-mm D] [--retreat-mm D] [--max-tilt-deg T] [--hold-ms "
    "MS]\n"
    "                          [--override PCT] [--calibration FILE] [--pot-x M] [--pot-y M]\n"
    "  Brings the gripper's TCP to the centre of leaf N of a processed session (results/\n"
    "  traits.json: skeleton midpoint and surface normal), approaching and retreating along\n"
    "  the normal: gripper open, approach, touch, close, open, retreat. Prints the TCP the arm\n"
    "  reached (read back from the controller) and its distance from the target.\n"
    "  --leaf N          leaf index as in traits.json (1 = lowest)\n"
    "  --arm HOST:PORT   the arm controller or melfa-sim (port default 10001)\n"
    "  --plan-only       check the probe (IK, safety volume, stem keep-out) and move nothing;\n"
    "                    without --arm it plans from melfa-sim's power-up joints\n"
    "  --approach-mm D   approach pose this far out along the normal (default 50)\n"
    "  --retreat-mm D    retreat pose this far out along the normal (default 80)\n"
    "  --max-tilt-deg T  when the normal itself is refused, tilt the approach up to T deg from\n"
    "                    it (default 30; 0 = strictly along the normal)\n"
    "  --hold-ms MS      how long the closed gripper holds the leaf (default 500)\n"
    "  --override PCT    arm speed override, 1..30 (default 10)\n"
    "  --calibration F   take the gripper mounting from this calibration file instead of the\n"
    "                    session's; an identity mounting (not calibrated) is refused\n"
    "  --pot-x M, --pot-y M  the pot axis in the base frame, metres (default: the simulated\n"
    "                    station's 0.80, 0); it centres the stem keep-out\n"
    "  Ctrl-C stops the arm; a held leaf is let go first.\n"
    "Exit: 0 probed (or reachable with --plan-only), 1 the arm failed, 2 bad arguments, no such\n"
    "      leaf or an unreachable leaf.\n";

class InterruptFlag final : public core::Progress {
 public:
  void report(double, std::string_view stage) override { std::cerr << "probe: " << stage << "\n"; }
  bool cancelled() const override { return ctrlCPressed(); }
};

std::string mm(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

void printPlan(const devices::GripperProbePlan& p, const devices::GripperProbeOptions& o) {
  if (!p.reachable()) {
    std::cerr << p.reason << "\n";
    return;
  }
  std::cerr << "leaf " << p.leaf_index << ": TCP target " << mm(p.T_base_gripper.translation())
            << ", roll " << p.roll_deg << " deg, approach tilted " << p.tilt_deg
            << " deg from the normal; approach flange "
            << mm(p.T_base_flange_approach.translation()) << ", touch flange "
            << mm(p.T_base_flange_touch.translation()) << ", retreat flange "
            << mm(p.T_base_flange_retreat.translation()) << " (approach " << o.approach_m * 1e3
            << " mm, retreat " << o.retreat_m * 1e3 << " mm)\n";
}

}  // namespace

int runProbeCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "probe", kUsage,
                               {"arm", "leaf", "approach-mm", "retreat-mm", "max-tilt-deg",
                                "hold-ms", "override", "calibration", "pot-x", "pot-y"},
                               {"plan-only"}, exit_code);
  if (!args) return exit_code;
  auto bad = [](const std::string& what) {
    std::cerr << "phenoarm-cli probe: " << what << "\n";
    return 2;
  };
  if (args->positional().size() != 1) return bad("give exactly one SESSION_DIR (see --help)");
  const std::string dir = args->positional().front();
  const bool plan_only = args->has("plan-only");
  if (!args->has("leaf"))
    return bad("--leaf N is required (the leaf index in results/traits.json)");
  if (!args->has("arm") && !plan_only)
    return bad("--arm HOST:PORT is required (e.g. 127.0.0.1:10001 for melfa-sim), or --plan-only");
  auto leaf_index = args->integer("leaf", 0, 1, 1000);
  auto approach = args->number("approach-mm", 50, 10, 300);
  auto retreat = args->number("retreat-mm", 80, 10, 300);
  auto max_tilt = args->number("max-tilt-deg", 30, 0, 60);
  auto hold = args->integer("hold-ms", 500, 0, 60000);
  auto override_pct = args->integer("override", 10, 1, 100);
  const devices::StationConfig sim_station = devices::simulatedStationConfig();
  auto pot_x = args->number("pot-x", sim_station.plant_base_base.x(), -1.0, 1.0);
  auto pot_y = args->number("pot-y", sim_station.plant_base_base.y(), -1.0, 1.0);
  for (const core::Error* e :
       {leaf_index ? nullptr : &leaf_index.error(), approach ? nullptr : &approach.error(),
        retreat ? nullptr : &retreat.error(), max_tilt ? nullptr : &max_tilt.error(),
        hold ? nullptr : &hold.error(), override_pct ? nullptr : &override_pct.error(),
        pot_x ? nullptr : &pot_x.error(), pot_y ? nullptr : &pot_y.error()})
    if (e) return bad(e->message);

  devices::GripperProbeOptions options;
  options.approach_m = *approach * 1e-3;
  options.retreat_m = *retreat * 1e-3;
  options.max_tilt_deg = *max_tilt;
  std::optional<core::Pose> gripper_mounting;
  if (auto file = args->value("calibration")) {
    auto calibration = calib::readCalibrationFile(*file);
    if (!calibration) return bad(calibration.error().message);
    gripper_mounting = calibration->gripper.T_flange_sensor;
  }
  devices::StationConfig station = sim_station;
  station.plant_base_base.x() = *pot_x;
  station.plant_base_base.y() = *pot_y;
  station.safety.plant.centre_xy_m = Eigen::Vector2d(*pot_x, *pot_y);
  auto setup = devices::setUpLeafProbe(dir, static_cast<int>(*leaf_index), station, options,
                                       gripper_mounting);
  if (!setup) return bad(setup.error().message);
  for (const auto& w : setup->warnings) std::cerr << "phenoarm-cli probe: warning: " << w << "\n";
  options = setup->options;
  const devices::LeafTargetFrame* frame = &setup->frame;
  const int leaf = setup->leaf_index;

  if (plan_only && !args->has("arm")) {
    const devices::GripperProbePlan plan = devices::planGripperProbe(
        station, *frame, leaf, devices::MelfaSimOptions{}.start_joints, options);
    printPlan(plan, options);
    return plan.reachable() ? 0 : 2;
  }

  auto address = devices::parseArmAddress(*args->value("arm"));
  if (!address) return bad(address.error().message);
  devices::MelfaClientOptions arm_options;
  arm_options.host = address->host;
  arm_options.port = address->port;
  arm_options.override_percent = static_cast<int>(*override_pct);
  arm_options.safety = devices::probeSafetyConfig(station, options);  // the driver checks too
  devices::MelfaClient arm(arm_options);
  if (auto c = arm.connect(); !c) {
    std::cerr << "phenoarm-cli probe: " << c.error().message << "\n";
    return 1;
  }
  auto joints = arm.readJoints();
  if (!joints) {
    std::cerr << "phenoarm-cli probe: reading the arm's joints: " << joints.error().message << "\n";
    return 1;
  }
  const devices::GripperProbePlan plan =
      devices::planGripperProbe(station, *frame, leaf, *joints, options);
  printPlan(plan, options);
  if (plan_only || !plan.reachable()) {
    arm.shutdown();
    return plan.reachable() ? 0 : 2;
  }

  // Ctrl-C sets a flag; this watcher turns it into a stop of the running move.
  catchCtrlC();
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done) {
      if (ctrlCPressed()) {
        arm.requestStop();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  InterruptFlag progress;
  devices::ProbeRunOptions run_options;
  run_options.T_flange_gripper = options.T_flange_gripper;
  run_options.hold = std::chrono::milliseconds(*hold);
  auto run = devices::executeGripperProbe(arm, plan, progress, run_options);
  done = true;
  watcher.join();
  arm.shutdown();
  if (!run) {
    std::cerr << "phenoarm-cli probe: " << run.error().message << "\n";
    return 1;
  }
  const Eigen::Vector3d reached = run->T_base_gripper_reached.translation();
  const Eigen::Vector3d target = plan.T_base_gripper.translation();
  std::printf("leaf %d probed: TCP reached %s, target %s, %.3f mm apart\n", leaf,
              mm(reached).c_str(), mm(target).c_str(), (reached - target).norm() * 1e3);
  return 0;
}

}  // namespace phenoarm::app
