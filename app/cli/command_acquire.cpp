// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>
#include <memory>
#include <string>


#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/ctrl_c.h"
#include "calibration/calibration_store.h"
#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/acquisition/simulated_station.h"
#include "devices/arm/arm_address.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_controller_sim.h"
#include "devices/tof/replay_tof_camera.h"
#include "devices/tof/sim_tof_camera.h"

namespace phenoarm::app {
namespace {

namespace sim = devices::sim;

constexpr const char* kUsage =
    "usage: phenoarm-cli acquire --arm HOST[:PORT] [--tof sim|replay] [--replay SESSION]\n"
    "                            [--plant-id ID] [--out DIR] [--views N] [--distance M]\n"
    "                            [--elevation DEG] [--seed S] [--stage V2..V5] [--override PCT]\n"
    "                            [--settle-ms MS] [--created ISO] [--calibration FILE] [--plan-only]\n"
    "  Moves the arm through N views on an arc around the simulated station's plant, captures a\n"
    "  ToF frame at each pose the arm reached and writes one session under DIR; prints its "
    "folder.\n"
    "  --arm HOST:PORT  the arm controller or melfa-sim (port default 10001)\n"
    "  --tof sim        simulated SR4000: renders the simulated plant from the pose the arm\n"
    "                   reports (default)\n"
    "  --tof replay     plays back the views of --replay SESSION instead\n"
    "  --plant-id ID    names the session (default SIM-<seed>)\n"
    "  --out DIR        where the session folder goes (default: sessions)\n"
    "  --views N        views on the arc, spread over -35..35 deg (default 5)\n"
    "  --distance M     camera to plant, metres (default 0.7)\n"
    "  --elevation DEG  view elevation above the horizontal (default 40)\n"
    "  --seed S         simulated plant (default 1); --stage V its growth stage (default from S)\n"
    "  --override PCT   arm speed override, 1..30 (default 10)\n"
    "  --settle-ms MS   wait at each view before capturing (default 200)\n"
    "  --created ISO    creation time YYYY-MM-DDThh:mm:ssZ (default now; fixes the session id)\n"
    "  --calibration F  the calibration file in force (phenoarm.calibration/1); the session\n"
    "                   records it (default: the thesis's dimension-method mounting)\n"
    "  (phenoarm-cli run takes the same options, then processes the session.)\n"
    "  --plan-only      print the plan and whether each view is reachable; move nothing\n"
    "  Ctrl-C stops the arm and keeps what was recorded, marked incomplete.\n"
    "Exit: 0 session written, 1 acquisition failed (the message says what was kept),\n"
    "      2 bad arguments or an unreachable plan.\n";

void printPlan(const devices::ViewPlan& plan) {
  for (const devices::PlannedView& v : plan.views) {
    const Eigen::Vector3d c = v.T_base_tof.translation() * 1e3;
    std::cerr << "view " << v.index << ": azimuth " << v.azimuth_deg << " deg, camera at (" << c.x()
              << ", " << c.y() << ", " << c.z()
              << ") mm: " << (v.reachable() ? std::string("reachable") : v.reason) << "\n";
  }
}

}  // namespace

int acquireFromCommandLine(int argc, char** argv, const char* command, std::filesystem::path& session) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, command, kUsage,
                               {"arm", "tof", "replay", "plant-id", "out", "views", "distance",
                                "elevation", "seed", "stage", "override", "settle-ms", "created", "calibration"},
                               {"plan-only"}, exit_code);
  if (!args) return exit_code;
  auto bad = [](const std::string& what) {
    std::cerr << "phenoarm-cli acquire: " << what << "\n" << kUsage;
    return 2;
  };
  const bool plan_only = args->has("plan-only");
  if (!args->has("arm") && !plan_only)
    return bad("--arm HOST:PORT is required (e.g. 127.0.0.1:10001 for melfa-sim)");
  const auto default_views = static_cast<long long>(sim::ViewArc{}.azimuths_deg.size());
  auto views = args->integer("views", default_views, 1, 12);
  auto seed = args->integer("seed", 1, 0, (1LL << 62));
  auto override_pct = args->integer("override", 10, 1, 100);
  auto settle_ms = args->integer("settle-ms", 200, 0, 60000);
  auto distance = args->number("distance", 0.7, 0.1, 2.0);
  auto elevation = args->number("elevation", 40, -30, 90);
  for (const core::Error* e :
       {views ? nullptr : &views.error(), seed ? nullptr : &seed.error(),
        override_pct ? nullptr : &override_pct.error(), settle_ms ? nullptr : &settle_ms.error(),
        distance ? nullptr : &distance.error(), elevation ? nullptr : &elevation.error()})
    if (e) return bad(e->message);
  const std::string tof = args->value("tof").value_or("sim");
  if (tof != "sim" && tof != "replay") return bad("--tof takes sim or replay, not \"" + tof + "\"");
  if (tof == "replay" && !args->has("replay"))
    return bad("--tof replay needs --replay SESSION_DIR");

  const sim::SceneParams scene = devices::acquisitionSceneParams();
  sim::MaizePlantParams plant_params;
  plant_params.stage = sim::growthStageForSeed(static_cast<std::uint64_t>(*seed));
  if (auto text = args->value("stage")) {
    auto stage = sim::parseGrowthStage(*text);
    if (!stage) return bad(stage.error().message);
    plant_params.stage = *stage;
  }

  devices::StationConfig station = devices::simulatedStationConfig(scene);
  // The simulated camera sits where the simulator mounted it, whatever the file says: a wrong
  // calibration file then shows up as badly merged views, as on the real station.
  const core::Pose simulated_flange_tof = station.calibration.T_flange_tof;
  if (auto file = args->value("calibration")) {
    auto calibration = calib::readCalibrationFile(*file);
    if (!calibration) {
      std::cerr << "phenoarm-cli acquire: " << calibration.error().message << "\n";
      return 2;
    }
    station.calibration = calib::toSessionCalibration(*calibration, *file);
    station.safety.T_flange_camera = station.calibration.T_flange_tof;
  }
  sim::ViewArc arc;
  arc.distance_m = *distance;
  arc.elevation_deg = *elevation;
  arc.azimuths_deg = devices::spreadAzimuths(static_cast<int>(*views));

  if (plan_only && !args->has("arm")) {
    // No arm to ask: plan from melfa-sim's power-up joints.
    const devices::ViewPlan plan =
        devices::planViews(station, arc, devices::MelfaSimOptions{}.start_joints);
    printPlan(plan);
    return plan.allReachable() ? 0 : 2;
  }

  auto address = devices::parseArmAddress(*args->value("arm"));
  if (!address) return bad(address.error().message);
  devices::MelfaClientOptions arm_options;
  arm_options.host = address->host;
  arm_options.port = address->port;
  arm_options.override_percent = static_cast<int>(*override_pct);
  arm_options.safety = station.safety;  // the driver checks every target against the station
  devices::MelfaClient arm(arm_options);
  const std::string where = address->host + ":" + std::to_string(address->port);
  if (auto c = arm.connect(); !c) {
    std::cerr << "phenoarm-cli acquire: " << c.error().message << "\n";
    return 1;
  }
  auto joints = arm.readJoints();
  if (!joints) {
    std::cerr << "phenoarm-cli acquire: reading the arm's joints: " << joints.error().message
              << "\n";
    return 1;
  }
  const devices::ViewPlan plan = devices::planViewsNearestFirst(station, arc, *joints);
  if (plan_only || !plan.allReachable()) {
    printPlan(plan);
    if (!plan.allReachable())
      std::cerr
          << "phenoarm-cli acquire: the plan has unreachable views, nothing was moved; change "
             "--distance, --elevation or --views.\n";
    return plan.allReachable() ? 0 : 2;
  }

  devices::AcquisitionRequest request;
  request.plant.id = args->value("plant-id").value_or("SIM-" + std::to_string(*seed));
  request.station = station;
  request.plan = plan;
  request.arm_info = {{"model", arm.robotType().empty() ? "RV-3SD" : arm.robotType()},
                      {"controller", "CR1D"},
                      {"backend", "tcp"},
                      {"address", where}};
  request.created_utc = args->value("created").value_or("");

  std::unique_ptr<devices::TofCamera> camera;
  if (tof == "sim") {
    devices::SimulatedStationWorld world =
        devices::buildSimulatedStationWorld(scene, plant_params, static_cast<std::uint64_t>(*seed));
    request.truth = world.plant.truth;
    request.plant.batch = "sim";
    devices::SimTofOptions tof_options;
    tof_options.T_flange_tof = simulated_flange_tof;
    tof_options.seed = static_cast<std::uint64_t>(*seed);
    // The frame shows the plant from where the controller says the flange is.
    camera = std::make_unique<devices::SimTofCamera>(
        world.world, [&arm] { return arm.readPose(); }, tof_options);
  } else {
    camera = std::make_unique<devices::ReplayTofCamera>(*args->value("replay"));
  }

  devices::SequencerOptions options;
  options.settle = std::chrono::milliseconds(*settle_ms);
  catchCtrlC();
  TerminalProgress progress;
  const devices::AcquisitionResult result = devices::acquireSession(
      arm, *camera, request, args->value("out").value_or("sessions"), options, progress);
  progress.finish();
  arm.shutdown();
  if (!result.status) {
    std::cerr << "phenoarm-cli acquire: " << result.status.error().message << "\n";
    return result.status.error().code == core::ErrorCode::InvalidInput && result.views_recorded == 0
               ? 2
               : 1;
  }
  session = result.folder;
  return 0;
}

int runAcquireCommand(int argc, char** argv) {
  std::filesystem::path session;
  const int code = acquireFromCommandLine(argc, argv, "acquire", session);
  if (code == 0) std::cout << session.string() << "\n";
  return code;
}

}  // namespace phenoarm::app
