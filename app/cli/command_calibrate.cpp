// SPDX-License-Identifier: GPL-3.0-or-later
#include <atomic>
#include <cmath>
#include <csignal>
#include <ctime>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli/args.h"
#include "app/cli/calibrate_report.h"
#include "app/cli/commands.h"
#include "calibration/calibration_session.h"
#include "calibration/calibration_store.h"
#include "calibration/tof_calibration_board.h"
#include "core/utc_time.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/arm_address.h"
#include "devices/arm/melfa_client.h"

namespace phenoarm::app {
namespace {

constexpr double kDeg = M_PI / 180.0;

constexpr const char* kUsage =
    "usage: phenoarm-cli calibrate dslr|tof --arm HOST[:PORT] --out FILE [--views N]\n"
    "                   [--board-distance M] [--true-mounting-offset-mm X,Y,Z]\n"
    "                   [--true-mounting-rot-deg RX,RY,RZ] [--seed S] [--override PCT]\n"
    "                   [--calibration FILE]\n"
    "  Hand-eye calibration through the arm: moves to N views of the chessboard of the\n"
    "  simulated calibration station (centre at (150, -300, -250) mm in the base frame, tilted\n"
    "  10 deg towards the arm), captures and finds the board, solves the mounting with every\n"
    "  method, prints the leave-one-out residuals and the mounting found, and writes the\n"
    "  calibration file.\n"
    "  dslr: 9 x 6 corners of 16 mm in the DSLR image; also solves the DSLR intrinsics.\n"
    "  tof:  5 x 4 corners of 40 mm in the SR4000's amplitude image; each view's board pose\n"
    "        comes from the 3D points (plane fit, corner rays), then OpenCV's AX = XB methods\n"
    "        and a joint least squares over the mounting and the board pose.\n"
    "  --arm HOST:PORT   the arm controller or melfa-sim (port default 10001)\n"
    "  --out FILE        the calibration file to write (phenoarm.calibration/1)\n"
    "  --views N         board views planned (default 12, at least 10 recommended)\n"
    "  --board-distance M  camera to board centre, metres (default 0.5 dslr, 0.55 tof)\n"
    "  --true-mounting-offset-mm X,Y,Z  the simulated camera's true mounting differs from the\n"
    "                    drawing's by this translation in the flange frame (default 0,0,0)\n"
    "  --true-mounting-rot-deg RX,RY,RZ  ... and by this rotation about the flange axes, X then\n"
    "                    Y then Z (default 0,0,0)\n"
    "  --seed S          image / range noise seed (default 1)\n"
    "  --override PCT    arm speed override, 1..30 (default 10)\n"
    "  --calibration F   the calibration in force: the mounting of the sensor calibrated plans\n"
    "                    the views, the other mountings are kept in the output (default: the\n"
    "                    thesis's dimension-method values)\n"
    "  Views the arm cannot take safely are skipped with the reason; frames without the board\n"
    "  are listed and skipped. Ctrl-C or an arm error stops the arm and writes nothing.\n"
    "Exit: 0 written, 1 calibration or arm failed, 2 bad arguments or a degenerate pose set.\n";

std::atomic<bool> g_interrupted{false};
std::atomic<devices::Arm*> g_arm{nullptr};

extern "C" void onCalibrateInterrupt(int) {
  g_interrupted = true;
  // requestStop() only stores an atomic flag, which a signal handler may do.
  if (devices::Arm* arm = g_arm.load()) arm->requestStop();
}

int bad(const std::string& what) {
  std::cerr << "phenoarm-cli calibrate: " << what << "\n" << kUsage;
  return 2;
}

// "X,Y,Z" with each |value| <= limit.
core::Result<Eigen::Vector3d> triple(const Args& args, const std::string& name, double limit) {
  auto text = args.value(name);
  if (!text) return Eigen::Vector3d(Eigen::Vector3d::Zero());
  Eigen::Vector3d v;
  std::istringstream in(*text);
  char c1 = 0, c2 = 0;
  if ((in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) && c1 == ',' && c2 == ',' &&
      (in >> std::ws).eof() && v.cwiseAbs().maxCoeff() <= limit)
    return v;
  std::ostringstream m;
  m << "--" << name << " takes three comma-separated numbers within +-" << limit
    << " (e.g. 2,-3,1.5), not \"" << *text << "\"";
  return core::makeError(core::ErrorCode::InvalidInput, m.str());
}

// Prints progress to stderr and stops at Ctrl-C.
class CliObserver final : public calib::CalibrationObserver {
 public:
  void captured(const calib::CalibrationViewReport& view) override {
    std::cerr << "captured " << view.name << " (" << view.number << " of " << view.total << ")\n";
  }
  bool cancelled() const override { return g_interrupted; }
};

}  // namespace

int runCalibrateCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "calibrate", kUsage,
                               {"arm", "out", "views", "board-distance", "true-mounting-offset-mm",
                                "true-mounting-rot-deg", "seed", "override", "calibration"},
                               {}, exit_code);
  if (!args) return exit_code;
  const std::vector<std::string>& what = args->positional();
  if (what.size() != 1 || (what[0] != "dslr" && what[0] != "tof"))
    return bad("say what to calibrate: 'calibrate dslr' or 'calibrate tof'");
  if (!args->has("arm")) return bad("--arm HOST:PORT is required (e.g. 127.0.0.1:10001)");
  if (!args->has("out")) return bad("--out FILE is required");
  const bool tof = what[0] == "tof";
  auto views = args->integer("views", 12, 1, 40);
  auto seed = args->integer("seed", 1, 0, (1LL << 62));
  auto override_pct = args->integer("override", 10, 1, 100);
  auto distance = tof ? args->number("board-distance", calib::kTofBoardDistanceM, 0.5, 0.9)
                      : args->number("board-distance", 0.5, 0.45, 0.8);
  auto offset_mm = triple(*args, "true-mounting-offset-mm", 50.0);
  auto rot_deg = triple(*args, "true-mounting-rot-deg", 10.0);
  for (const core::Error* e :
       {views ? nullptr : &views.error(), seed ? nullptr : &seed.error(),
        override_pct ? nullptr : &override_pct.error(), distance ? nullptr : &distance.error(),
        offset_mm ? nullptr : &offset_mm.error(), rot_deg ? nullptr : &rot_deg.error()})
    if (e) return bad(e->message);
  auto address = devices::parseArmAddress(*args->value("arm"));
  if (!address) return bad(address.error().message);

  calib::CalibrationSessionParams params;
  params.sensor = tof ? calib::CalibrationSensor::Tof : calib::CalibrationSensor::Dslr;
  params.views = static_cast<int>(*views);
  params.board_distance_m = *distance;
  params.true_offset_m = *offset_mm * 1e-3;
  params.true_rotation_rad = *rot_deg * kDeg;
  params.seed = static_cast<std::uint64_t>(*seed);
  if (auto file = args->value("calibration")) {
    auto read = calib::readCalibrationFile(*file);
    if (!read) return bad(read.error().message);
    params.calibration = *read;
  }
  devices::StationConfig station = devices::simulatedStationConfig();
  station.safety.T_flange_camera = params.calibration.tof.T_flange_sensor;  // the ToF body
  if (core::Status s = devices::checkSafeOverride(station.safety, static_cast<int>(*override_pct));
      !s)
    return bad(s.error().message);
  const calib::CalibrationPlan plan = calib::planCalibration(params);
  if (!plan.pose_check)
    return bad("the planned views cannot determine the mounting: " +
               plan.pose_check.error().message + " (raise --views)");

  devices::MelfaClientOptions arm_options;
  arm_options.host = address->host;
  arm_options.port = address->port;
  arm_options.override_percent = static_cast<int>(*override_pct);
  arm_options.safety = station.safety;
  devices::MelfaClient arm(arm_options);
  if (auto s = arm.connect(); !s) {
    std::cerr << "phenoarm-cli calibrate: " << s.error().message << "\n";
    return 1;
  }
  auto joints = arm.readJoints();
  if (!joints) {
    std::cerr << "phenoarm-cli calibrate: reading the arm's joints: " << joints.error().message
              << "\n";
    return 1;
  }
  const calib::CalibrationRoute route = calib::routeCalibration(plan, station.safety, *joints);
  for (const calib::CalibrationMove& m : route.moves.skipped)
    std::cerr << "skipping view_" << m.index << ": " << m.reason << "\n";
  if (!route.pose_check) {
    arm.shutdown();
    return bad("the reachable views cannot determine the mounting, nothing was moved: " +
               route.pose_check.error().message);
  }

  struct sigaction action {};
  action.sa_handler = onCalibrateInterrupt;
  g_arm = &arm;
  sigaction(SIGINT, &action, nullptr);
  CliObserver observer;
  auto captures = calib::captureCalibrationViews(arm, plan, route.moves, observer);
  g_arm = nullptr;
  if (!captures) {
    std::cerr << "phenoarm-cli calibrate: " << captures.error().message << ", nothing written.\n";
    return 1;
  }

  auto outcome = calib::solveCalibration(plan, *captures, core::utcNow());
  if (!outcome) {
    std::cerr << "phenoarm-cli calibrate: " << outcome.error().message << "\nnothing written.\n";
    return 1;
  }
  for (const calib::CalibrationSkip& s : outcome->skipped)
    std::cout << (tof ? "skipped frame " : "skipped image ") << s.name << ": " << s.reason << "\n";
  if (outcome->tof)
    printTofReport(*outcome->tof, plan.drawing, plan.truth);
  else
    printReport(*outcome->dslr, plan.nominal, plan.truth);
  if (g_interrupted) {
    std::cerr << "phenoarm-cli calibrate: cancelled; nothing written.\n";
    return 1;
  }
  if (core::Status s = calib::writeCalibrationFile(*args->value("out"), outcome->calibration); !s) {
    std::cerr << "phenoarm-cli calibrate: " << s.error().message << "\n";
    return 1;
  }
  std::cout << "wrote " << *args->value("out") << "\n";
  return 0;
}

}  // namespace phenoarm::app
