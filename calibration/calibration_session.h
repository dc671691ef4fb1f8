// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "calibration/calibration_moves.h"
#include "calibration/calibration_store.h"
#include "calibration/chessboard.h"
#include "calibration/dslr_hand_eye.h"
#include "calibration/tof_hand_eye.h"
#include "core/result.h"
#include "core/types.h"
#include "devices/arm/arm.h"
#include "devices/arm/safety_volume.h"

/// The hand-eye calibration run through the arm, shared by `phenoarm-cli calibrate` and the
/// GUI's calibration wizard: plan the board views, order them into safe moves, move to each
/// and capture (the simulated station's DSLR board images or SR4000 frames), detect the
/// board, solve the mounting with every method, and build the calibration file contents.
/// Each step is a function so that a caller can show its result before the next one.
namespace phenoarm::calib {

enum class CalibrationSensor { Dslr, Tof };

/// "dslr" or "tof", as the command line spells them.
const char* sensorName(CalibrationSensor sensor);

/// What to calibrate and how the views are planned.
struct CalibrationSessionParams {
  CalibrationSensor sensor = CalibrationSensor::Dslr;
  int views = 12;                ///< board views planned (at least 10 recommended)
  double board_distance_m = 0;   ///< camera to board centre; 0 = 0.5 (DSLR), 0.55 (ToF)
  /// The calibration in force: the calibrated sensor's mounting plans the views, the other
  /// mountings are kept in the output.
  CalibrationSet calibration = dimensionMethodDefaults();
  /// The simulated camera's true mounting differs from the drawing's by this translation
  /// (flange frame, metres) and rotation about the flange axes X then Y then Z (radians).
  Eigen::Vector3d true_offset_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_rotation_rad = Eigen::Vector3d::Zero();
  std::uint64_t seed = 1;  ///< image / range noise seed
};

/// The planned views, before the arm is asked anything.
struct CalibrationPlan {
  CalibrationSessionParams params;
  ChessboardSpec board;
  core::Pose T_base_board = core::Pose::Identity();
  core::Pose nominal = core::Pose::Identity();  ///< the sensor's mounting in force
  core::Pose drawing = core::Pose::Identity();  ///< the bracket drawing's (dimension method)
  core::Pose truth = core::Pose::Identity();    ///< the simulated camera's true mounting
  std::vector<core::Pose> T_base_camera;        ///< planned camera poses
  std::vector<core::Pose> T_base_flange;        ///< the same as flange targets (through nominal)
  /// checkPoseSet of the planned flange targets: fails when they cannot determine the
  /// mounting (the message says which poses to add).
  core::Status pose_check = core::Ok{};
};

/// The views on the station's calibration board (sim_board_dslr.h, tof_calibration_board.h)
/// for `params`: planBoardViews with tilts and rolls the board's place was chosen for (25 and
/// 20 degrees for the DSLR, 20 and 15 for the ToF, whose board fills more of its view). Pure.
CalibrationPlan planCalibration(const CalibrationSessionParams& params);

/// The planned views in the order the arm takes them from `start`, the refused ones with the
/// reason (planCalibrationMoves with the plan's nominal mounting), and checkPoseSet of the
/// reachable ones. Pure.
struct CalibrationRoute {
  CalibrationMoves moves;
  core::Status pose_check = core::Ok{};
};
CalibrationRoute routeCalibration(const CalibrationPlan& plan, const devices::SafetyConfig& safety,
                                  const devices::JointVector& start);

/// One captured view, as reported while capturing.
struct CalibrationViewReport {
  int index = 0;         ///< in the view plan
  std::string name;      ///< "view_<index>"
  int number = 0;        ///< 1-based position in the route
  int total = 0;         ///< views in the route
  core::Pose T_base_flange = core::Pose::Identity();  ///< as the arm reported it
  cv::Mat image;         ///< 8-bit grey: the DSLR image or the ToF amplitude image
  /// The board's inner corners found in `image` (pixels, canonical order); empty when the
  /// board was not found, and `problem` then says why.
  std::vector<cv::Point2f> corners;
  std::string problem;
};

/// What the capture loop tells its caller, and how it is cancelled. Called on the capturing
/// thread.
class CalibrationObserver {
 public:
  virtual ~CalibrationObserver() = default;
  /// Before the move to view `number` of `total`.
  virtual void moving(int /*number*/, int /*total*/, const std::string& /*name*/) {}
  /// After a view was captured and the board looked for.
  virtual void captured(const CalibrationViewReport& /*view*/) {}
  /// Checked before every move and after the last capture; true stops the loop (the caller
  /// also calls Arm::requestStop() to end a move in progress).
  virtual bool cancelled() const { return false; }
};

/// Everything captured along the route (only the calibrated sensor's part is filled).
struct CalibrationCaptures {
  std::vector<BoardImage> images;
  std::vector<TofBoardFrame> frames;
};

/// Moves `arm` (connected) along `route` and captures each view with the simulated sensor of
/// `plan` (it sees the board from where the arm reports the flange, through plan.truth). On
/// any failure or cancellation the arm is stopped and shut down and the error says what
/// happened and where ("cancelled before view_3", "moving to view_3: ..."), Cancelled for a
/// cancellation. On success the arm is shut down.
core::Result<CalibrationCaptures> captureCalibrationViews(devices::Arm& arm,
                                                          const CalibrationPlan& plan,
                                                          const CalibrationMoves& route,
                                                          CalibrationObserver& observer);

/// One method's residuals, for a table.
struct CalibrationMethodRow {
  std::string method;
  std::string failure;  ///< empty when solved
  core::Pose T_flange_sensor = core::Pose::Identity();
  double loo_translation_rms_mm = 0, loo_rotation_rms_deg = 0;
  double spread_translation_rms_mm = 0, spread_rotation_rms_deg = 0;
};

/// A view the solver did not use, and why.
struct CalibrationSkip {
  std::string name;
  std::string reason;
};

/// The solved calibration.
struct CalibrationOutcome {
  CalibrationSensor sensor = CalibrationSensor::Dslr;
  std::vector<CalibrationMethodRow> methods;
  std::size_t best = 0;  ///< index into methods of the chosen one
  std::vector<std::string> used;
  std::vector<CalibrationSkip> skipped;
  core::Pose recovered = core::Pose::Identity();  ///< the chosen method's mounting
  /// The calibration file contents: the input calibration with the sensor's mounting (and
  /// for the DSLR its intrinsics) replaced.
  CalibrationSet calibration;
  std::optional<DslrHandEyeResult> dslr;  ///< the full solver result (reports)
  std::optional<TofHandEyeResult> tof;
};

/// Solves the mounting from the captures (calibrateDslrHandEye or calibrateTofHandEye) and
/// builds the calibration dated `date`. Fails as the solver does (too few views with the
/// board, degenerate usable poses); when no view showed the board the message says to check
/// the board's place and lighting.
core::Result<CalibrationOutcome> solveCalibration(const CalibrationPlan& plan,
                                                  const CalibrationCaptures& captures,
                                                  const std::string& date);

/// Distance (mm) and rotation angle (degrees) between two mountings.
double mountingDistanceMm(const core::Pose& a, const core::Pose& b);
double mountingAngleDeg(const core::Pose& a, const core::Pose& b);

}  // namespace phenoarm::calib
