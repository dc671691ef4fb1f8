// SPDX-License-Identifier: GPL-3.0-or-later
#include <atomic>
#include <cmath>
#include <csignal>
#include <ctime>
#include <iostream>
#include <sstream>

#include "app/cli/args.h"
#include "app/cli/calibrate_moves.h"
#include "app/cli/calibrate_report.h"
#include "app/cli/commands.h"
#include "calibration/calibration_store.h"
#include "calibration/dslr_hand_eye.h"
#include "calibration/pose_set_check.h"
#include "calibration/sim_board_dslr.h"
#include "calibration/view_plan.h"
#include "core/thesis_mountings.h"
#include "core/utc_time.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/arm_address.h"
#include "devices/arm/melfa_client.h"

namespace phenoarm::app {
namespace {

constexpr double kDeg = M_PI / 180.0;

constexpr const char* kUsage =
    "usage: phenoarm-cli calibrate dslr --arm HOST[:PORT] --out FILE [--views N]\n"
    "                   [--board-distance M] [--true-mounting-offset-mm X,Y,Z]\n"
    "                   [--true-mounting-rot-deg RX,RY,RZ] [--seed S] [--override PCT]\n"
    "                   [--calibration FILE]\n"
    "  Hand-eye calibration of the DSLR: moves the arm to N views of the chessboard of the\n"
    "  simulated calibration station (9 x 6 corners of 16 mm, centre at (150, -300, -250) mm in\n"
    "  the base frame, tilted 10 deg towards the arm), captures and detects the board, solves the\n"
    "  intrinsics and T_flange_dslr with every OpenCV hand-eye method, prints the leave-one-out\n"
    "  residuals and the mounting found, and writes the calibration file.\n"
    "  --arm HOST:PORT   the arm controller or melfa-sim (port default 10001)\n"
    "  --out FILE        the calibration file to write (phenoarm.calibration/1)\n"
    "  --views N         board views planned (default 12, at least 10 recommended)\n"
    "  --board-distance M  camera to board centre, metres (default 0.5)\n"
    "  --true-mounting-offset-mm X,Y,Z  the simulated DSLR's true mounting differs from the\n"
    "                    drawing's by this translation in the flange frame (default 0,0,0)\n"
    "  --true-mounting-rot-deg RX,RY,RZ  ... and by this rotation about the flange axes, X then\n"
    "                    Y then Z (default 0,0,0)\n"
    "  --seed S          image noise seed (default 1)\n"
    "  --override PCT    arm speed override, 1..30 (default 10)\n"
    "  --calibration F   the calibration in force: its DSLR mounting plans the views, its ToF\n"
    "                    and gripper mountings are kept in the output (default: the thesis's\n"
    "                    dimension-method values)\n"
    "  Views the arm cannot take safely are skipped with the reason; images without the board\n"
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

// Grey copy of a delivered image (R = G = B for the simulator; a real one is weighted).
cv::Mat toGrey(const core::Image8& im) {
  cv::Mat grey(im.height, im.width, CV_8UC1);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      grey.at<std::uint8_t>(y, x) =
          im.channels == 1
              ? im.at(x, y)
              : static_cast<std::uint8_t>(
                    (299 * im.at(x, y, 0) + 587 * im.at(x, y, 1) + 114 * im.at(x, y, 2)) / 1000);
  return grey;
}

// Moves through the plan and captures; fills `images`. Returns 0, or the exit code after
// stopping the arm.
int captureViews(devices::MelfaClient& arm, devices::Dslr& dslr, const CalibrationMoves& moves,
                 std::vector<calib::BoardImage>& images) {
  auto fail = [&](const std::string& what) {
    arm.stop();
    arm.shutdown();
    std::cerr << "phenoarm-cli calibrate: " << what << "; the arm was stopped, nothing written.\n";
    return 1;
  };
  int k = 0;
  for (const CalibrationMove& m : moves.order) {
    const std::string name = "view_" + std::to_string(m.index);
    ++k;
    if (g_interrupted) return fail("cancelled before " + name);
    devices::MoveOptions options;
    options.configuration = devices::configurationOf(*m.joints);
    if (core::Status s = arm.moveTo(m.T_base_flange, options); !s)
      return fail(g_interrupted ? "cancelled during the move to " + name
                                : "moving to " + name + ": " + s.error().message);
    auto pose = arm.readPose();
    if (!pose) return fail("reading the pose at " + name + ": " + pose.error().message);
    auto shot = dslr.capture();
    if (!shot) return fail("capturing " + name + ": " + shot.error().message);
    images.push_back({name, toGrey(shot->rgb), *pose});
    std::cerr << "captured " << name << " (" << k << " of " << moves.order.size() << ")\n";
  }
  return 0;
}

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
    return bad("say what to calibrate: 'calibrate dslr' (the ToF route is not built yet)");
  if (what[0] == "tof")
    return bad("'calibrate tof' is not built yet; use the dimension method (calibration-init)");
  if (!args->has("arm")) return bad("--arm HOST:PORT is required (e.g. 127.0.0.1:10001)");
  if (!args->has("out")) return bad("--out FILE is required");
  auto views = args->integer("views", 12, 1, 40);
  auto seed = args->integer("seed", 1, 0, (1LL << 62));
  auto override_pct = args->integer("override", 10, 1, 100);
  auto distance = args->number("board-distance", 0.5, 0.45, 0.8);
  auto offset_mm = triple(*args, "true-mounting-offset-mm", 50.0);
  auto rot_deg = triple(*args, "true-mounting-rot-deg", 10.0);
  for (const core::Error* e :
       {views ? nullptr : &views.error(), seed ? nullptr : &seed.error(),
        override_pct ? nullptr : &override_pct.error(), distance ? nullptr : &distance.error(),
        offset_mm ? nullptr : &offset_mm.error(), rot_deg ? nullptr : &rot_deg.error()})
    if (e) return bad(e->message);
  auto address = devices::parseArmAddress(*args->value("arm"));
  if (!address) return bad(address.error().message);

  calib::CalibrationSet calibration = calib::dimensionMethodDefaults();
  if (auto file = args->value("calibration")) {
    auto read = calib::readCalibrationFile(*file);
    if (!read) return bad(read.error().message);
    calibration = *read;
  }
  devices::StationConfig station = devices::simulatedStationConfig();
  station.safety.T_flange_camera = calibration.tof.T_flange_sensor;  // the ToF body is mounted
  if (core::Status s = devices::checkSafeOverride(station.safety, static_cast<int>(*override_pct));
      !s)
    return bad(s.error().message);
  const core::Pose nominal = calibration.dslr.T_flange_sensor;
  // The simulator's camera sits off the drawing's mounting by the given amount.
  const core::Pose truth =
      calib::perturbedMounting(core::thesisFlangeDslr(), *offset_mm * 1e-3, *rot_deg * kDeg);

  calib::SimBoardDslrOptions sim;
  sim.T_flange_dslr = truth;
  sim.render.seed = static_cast<std::uint64_t>(*seed);
  calib::ViewPlanParams plan;
  plan.count = static_cast<int>(*views);
  plan.distance_m = *distance;
  plan.max_tilt_deg = 25.0;  // the board place was chosen so that these views are reachable
  plan.max_roll_deg = 20.0;
  const cv::Point3d c = sim.board.centre();
  const std::vector<core::Pose> T_base_dslr = calib::planBoardViews(
      sim.T_base_board * Eigen::Vector3d(c.x, c.y, c.z), calib::simCalibrationBoardNormal(), plan);
  std::vector<core::Pose> planned;
  for (const core::Pose& T : T_base_dslr) planned.push_back(T * nominal.inverse());
  if (core::Status s = calib::checkPoseSet(planned); !s)
    return bad("the planned views cannot determine the mounting: " + s.error().message +
               " (raise --views)");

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
  const CalibrationMoves moves =
      planCalibrationMoves(T_base_dslr, nominal, station.safety, *joints);
  for (const CalibrationMove& m : moves.skipped)
    std::cerr << "skipping view_" << m.index << ": " << m.reason << "\n";
  std::vector<core::Pose> reachable;
  for (const CalibrationMove& m : moves.order) reachable.push_back(m.T_base_flange);
  if (core::Status s = calib::checkPoseSet(reachable); !s) {
    arm.shutdown();
    return bad("the reachable views cannot determine the mounting, nothing was moved: " +
               s.error().message);
  }

  calib::SimBoardDslr dslr(sim, [&arm] { return arm.readPose(); });
  struct sigaction action {};
  action.sa_handler = onCalibrateInterrupt;
  g_arm = &arm;
  sigaction(SIGINT, &action, nullptr);
  std::vector<calib::BoardImage> images;
  const int captured = captureViews(arm, dslr, moves, images);
  g_arm = nullptr;
  if (captured != 0) return captured;
  arm.shutdown();

  calib::DslrHandEyeParams params;
  params.board = sim.board;
  const core::Result<calib::DslrHandEyeResult> result = calib::calibrateDslrHandEye(images, params);
  if (!result) {
    std::cerr << "phenoarm-cli calibrate: " << result.error().message << "\nnothing written.\n";
    return 1;
  }
  for (const calib::SkippedImage& s : result->skipped)
    std::cout << "skipped image " << s.name << ": " << s.reason << "\n";
  printReport(*result, nominal, truth);

  if (g_interrupted) {
    std::cerr << "phenoarm-cli calibrate: cancelled; nothing written.\n";
    return 1;
  }
  const std::string date = core::utcNow();
  calibration.dslr = result->bestMounting(date);
  calibration.dslr_intrinsics = result->intrinsics;
  calibration.dslr_intrinsics.date = date;
  if (core::Status s = calib::writeCalibrationFile(*args->value("out"), calibration); !s) {
    std::cerr << "phenoarm-cli calibrate: " << s.error().message << "\n";
    return 1;
  }
  std::cout << "wrote " << *args->value("out") << "\n";
  return 0;
}

}  // namespace phenoarm::app
