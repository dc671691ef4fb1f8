// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/calibration_session.h"

#include <cmath>
#include <memory>

#include "calibration/pose_set_check.h"
#include "calibration/sim_board_dslr.h"
#include "calibration/tof_board_view.h"
#include "calibration/tof_calibration_board.h"
#include "calibration/view_plan.h"
#include "core/thesis_mountings.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/rv3sd_kinematics.h"
#include "devices/sim/chessboard_mesh.h"
#include "devices/sim/scene.h"
#include "devices/tof/sim_tof_camera.h"

namespace phenoarm::calib {
namespace {

constexpr double kDeg = M_PI / 180.0;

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

// The world the simulated ToF sees at the calibration station: the station (table, pot, wall)
// without a plant, and the board.
devices::sim::Mesh tofCalibrationWorld(const ChessboardSpec& board, const core::Pose& T_base_board) {
  devices::sim::Mesh world = devices::sim::buildStationScene(devices::acquisitionSceneParams());
  devices::sim::ChessboardMeshParams mesh;
  mesh.inner_cols = board.inner_cols;
  mesh.inner_rows = board.inner_rows;
  mesh.square_m = board.square_m;
  mesh.margin_squares = board.margin_squares;
  world.append(devices::sim::buildChessboardMesh(mesh, T_base_board));
  return world;
}

// Stops the arm after a failure and says so.
core::Error stopped(devices::Arm& arm, core::ErrorCode code, const std::string& what) {
  arm.stop();
  arm.shutdown();
  return core::makeError(code, what + "; the arm was stopped");
}

}  // namespace

const char* sensorName(CalibrationSensor sensor) {
  return sensor == CalibrationSensor::Tof ? "tof" : "dslr";
}

double mountingDistanceMm(const core::Pose& a, const core::Pose& b) {
  return (a.translation() - b.translation()).norm() * 1e3;
}

double mountingAngleDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() / kDeg;
}

CalibrationPlan planCalibration(const CalibrationSessionParams& params) {
  const bool tof = params.sensor == CalibrationSensor::Tof;
  CalibrationPlan plan;
  plan.params = params;
  plan.nominal = tof ? params.calibration.tof.T_flange_sensor
                     : params.calibration.dslr.T_flange_sensor;
  plan.drawing = tof ? core::thesisFlangeTof() : core::thesisFlangeDslr();
  plan.truth = perturbedMounting(plan.drawing, params.true_offset_m, params.true_rotation_rad);
  plan.board = tof ? simTofCalibrationBoard() : simCalibrationBoard();
  plan.T_base_board = tof ? simTofCalibrationBoardPose() : simCalibrationBoardPose();
  ViewPlanParams views;
  views.count = params.views;
  views.distance_m = params.board_distance_m > 0 ? params.board_distance_m
                     : tof                       ? kTofBoardDistanceM
                                                 : 0.5;
  // The board place was chosen so that these views are reachable; the ToF's board fills more
  // of its field of view, hence smaller tilts and rolls.
  views.max_tilt_deg = tof ? 20.0 : 25.0;
  views.max_roll_deg = tof ? 15.0 : 20.0;
  const cv::Point3d c = plan.board.centre();
  plan.T_base_camera = planBoardViews(plan.T_base_board * Eigen::Vector3d(c.x, c.y, c.z),
                                      simCalibrationBoardNormal(), views);
  for (const core::Pose& T : plan.T_base_camera)
    plan.T_base_flange.push_back(T * plan.nominal.inverse());
  plan.pose_check = checkPoseSet(plan.T_base_flange);
  return plan;
}

CalibrationRoute routeCalibration(const CalibrationPlan& plan, const devices::SafetyConfig& safety,
                                  const devices::JointVector& start) {
  CalibrationRoute route;
  route.moves = planCalibrationMoves(plan.T_base_camera, plan.nominal, safety, start);
  std::vector<core::Pose> reachable;
  for (const CalibrationMove& m : route.moves.order) reachable.push_back(m.T_base_flange);
  route.pose_check = checkPoseSet(reachable);
  return route;
}

core::Result<CalibrationCaptures> captureCalibrationViews(devices::Arm& arm,
                                                          const CalibrationPlan& plan,
                                                          const CalibrationMoves& route,
                                                          CalibrationObserver& observer) {
  const bool tof = plan.params.sensor == CalibrationSensor::Tof;
  const auto flange_pose = [&arm] { return arm.readPose(); };
  std::unique_ptr<SimBoardDslr> dslr;
  std::unique_ptr<devices::SimTofCamera> camera;
  if (tof) {
    devices::SimTofOptions options;
    options.T_flange_tof = plan.truth;
    options.seed = plan.params.seed;
    camera = std::make_unique<devices::SimTofCamera>(
        tofCalibrationWorld(plan.board, plan.T_base_board), flange_pose, options);
  } else {
    SimBoardDslrOptions options;
    options.board = plan.board;
    options.T_base_board = plan.T_base_board;
    options.T_flange_dslr = plan.truth;
    options.render.seed = plan.params.seed;
    dslr = std::make_unique<SimBoardDslr>(options, flange_pose);
  }

  CalibrationCaptures out;
  const int total = static_cast<int>(route.order.size());
  int number = 0;
  for (const CalibrationMove& m : route.order) {
    CalibrationViewReport view;
    view.index = m.index;
    view.name = "view_" + std::to_string(m.index);
    view.number = ++number;
    view.total = total;
    if (observer.cancelled())
      return stopped(arm, core::ErrorCode::Cancelled, "cancelled before " + view.name);
    observer.moving(number, total, view.name);
    devices::MoveOptions options;
    options.configuration = devices::configurationOf(*m.joints);
    if (core::Status s = arm.moveTo(m.T_base_flange, options); !s)
      return observer.cancelled()
                 ? stopped(arm, core::ErrorCode::Cancelled,
                           "cancelled during the move to " + view.name)
                 : stopped(arm, s.error().code, "moving to " + view.name + ": " + s.error().message);
    auto pose = arm.readPose();
    if (!pose)
      return stopped(arm, pose.error().code,
                     "reading the pose at " + view.name + ": " + pose.error().message);
    view.T_base_flange = *pose;
    if (tof) {
      auto shot = camera->capture();
      if (!shot)
        return stopped(arm, shot.error().code,
                       "capturing " + view.name + ": " + shot.error().message);
      auto board = measureTofBoard(shot->cloud, plan.board);
      if (board) {
        view.image = board->amplitude8;
        view.corners = board->corners_px;
      } else {
        view.problem = board.error().message;
        if (auto amplitude = amplitudeImage8(shot->cloud)) view.image = *amplitude;
      }
      out.frames.push_back({view.name, std::move(shot->cloud), *pose});
    } else {
      auto shot = dslr->capture();
      if (!shot)
        return stopped(arm, shot.error().code,
                       "capturing " + view.name + ": " + shot.error().message);
      view.image = toGrey(shot->rgb);
      view.corners = detectBoardCorners(view.image, plan.board);
      if (view.corners.empty()) view.problem = "the board was not found in the image";
      out.images.push_back({view.name, view.image, *pose});
    }
    observer.captured(view);
  }
  if (observer.cancelled())
    return stopped(arm, core::ErrorCode::Cancelled, "cancelled after the last view");
  arm.shutdown();
  return out;
}

core::Result<CalibrationOutcome> solveCalibration(const CalibrationPlan& plan,
                                                  const CalibrationCaptures& captures,
                                                  const std::string& date) {
  CalibrationOutcome out;
  out.sensor = plan.params.sensor;
  out.calibration = plan.params.calibration;
  const std::size_t views = plan.params.sensor == CalibrationSensor::Tof ? captures.frames.size()
                                                                         : captures.images.size();
  // When no view is usable the solver's "fewer than 3" is true but not the useful advice.
  const auto explain = [views](core::Error e, std::size_t skipped) {
    if (views > 0 && skipped >= views)
      e.message += " The board was not found in any view: check that it stands at the "
                   "calibration station, uncovered and lit, and that the mounting in force is "
                   "roughly right (the views are aimed through it).";
    return e;
  };
  if (plan.params.sensor == CalibrationSensor::Tof) {
    TofHandEyeParams params;
    params.board = plan.board;
    auto result = calibrateTofHandEye(captures.frames, params);
    if (!result) {
      std::size_t missing = 0;
      for (const TofBoardFrame& f : captures.frames)
        if (!measureTofBoard(f.cloud, plan.board)) ++missing;
      return explain(result.error(), missing);
    }
    for (const TofHandEyeMethodResult& m : result->methods)
      out.methods.push_back({m.method, m.failure, m.T_flange_tof, m.loo_translation_rms_mm,
                             m.loo_rotation_rms_deg, m.spread_translation_rms_mm,
                             m.spread_rotation_rms_deg});
    for (const TofSkippedFrame& s : result->skipped) out.skipped.push_back({s.name, s.reason});
    out.used = result->used;
    out.best = result->best;
    out.calibration.tof = result->bestMounting(date, plan.drawing);
    out.tof = std::move(*result);
  } else {
    DslrHandEyeParams params;
    params.board = plan.board;
    auto result = calibrateDslrHandEye(captures.images, params);
    if (!result) {
      std::size_t missing = 0;
      for (const BoardImage& im : captures.images)
        if (detectBoardCorners(im.image, plan.board).empty()) ++missing;
      return explain(result.error(), missing);
    }
    for (const HandEyeMethodResult& m : result->methods)
      out.methods.push_back({m.method, m.failure, m.T_flange_dslr, m.loo_translation_rms_mm,
                             m.loo_rotation_rms_deg, m.spread_translation_rms_mm,
                             m.spread_rotation_rms_deg});
    for (const SkippedImage& s : result->skipped) out.skipped.push_back({s.name, s.reason});
    out.used = result->used;
    out.best = result->best;
    out.calibration.dslr = result->bestMounting(date);
    out.calibration.dslr_intrinsics = result->intrinsics;
    out.calibration.dslr_intrinsics.date = date;
    out.dslr = std::move(*result);
  }
  out.recovered = out.methods.at(out.best).T_flange_sensor;
  return out;
}

}  // namespace phenoarm::calib
