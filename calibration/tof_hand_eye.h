// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "calibration/calibration_store.h"
#include "calibration/chessboard.h"
#include "calibration/pose_set_check.h"
#include "calibration/tof_board_view.h"
#include "core/result.h"
#include "core/types.h"

namespace phenoarm::calib {

/// One ToF frame of the board and the arm pose it was taken from.
struct TofBoardFrame {
  std::string name;          ///< for messages, e.g. "view_3"
  core::Cloud cloud;         ///< organised, with amplitudes, tof frame
  core::Pose T_base_flange;  ///< as the controller reported it
};

/// Settings of calibrateTofHandEye.
struct TofHandEyeParams {
  ChessboardSpec board;
  TofBoardViewParams view;
  PoseSetCheckParams pose_check;
};

/// A frame that was not used, and why.
struct TofSkippedFrame {
  std::string name;
  std::string reason;
};

/// The hand-eye result of one method.
struct TofHandEyeMethodResult {
  /// "joint" (solveJointHandEye, started from the best OpenCV method) or an OpenCV
  /// calibrateHandEye method on the per-view board poses: "tsai", "park", "horaud", "andreff",
  /// "daniilidis".
  std::string method;
  std::string failure;  ///< empty when solved; else why, and the numbers are meaningless
  core::Pose T_flange_tof = core::Pose::Identity();
  /// Leave-one-out, as for the DSLR: for each view k, X is solved without k and the board pose
  /// in the base frame from view k (T_base_flange_k * X * T_tof_board_k) is compared with the
  /// mean of the others'. RMS over k of the board-centre distance (mm) and angle (degrees).
  double loo_translation_rms_mm = 0;
  double loo_rotation_rms_deg = 0;
  /// Same comparison with X from all views, each view against the mean of all.
  double spread_translation_rms_mm = 0;
  double spread_rotation_rms_deg = 0;
};

/// Everything calibrateTofHandEye found.
struct TofHandEyeResult {
  std::vector<std::string> used;  ///< names of the frames used, in input order
  std::vector<TofSkippedFrame> skipped;
  std::vector<TofBoardView> views;              ///< per used frame
  double plane_rms_mm = 0;                      ///< mean over views of the board plane fit's RMS
  double corner_fit_rms_mm = 0;                 ///< RMS over views of the per-view board fit
  std::vector<TofHandEyeMethodResult> methods;  ///< OpenCV's five in its order, then "joint"
  core::Pose T_base_board = core::Pose::Identity();  ///< where the joint solve put the board
  double joint_rms_mm = 0;  ///< RMS corner distance in the base frame of the joint solve
  /// Index into methods of the solved one with the lowest leave-one-out score: translation RMS
  /// plus rotation RMS times the mean camera-to-board distance (both in mm at the board).
  std::size_t best = 0;

  /// The best method's mounting as the calibration store keeps it, with residuals
  /// loo_translation_rms_mm, loo_rotation_rms_deg, plane_rms_mm, corner_fit_rms_mm,
  /// views_used, and its difference from `dimension` (the thesis mounting):
  /// vs_dimension_mm, vs_dimension_deg.
  MountingCalibration bestMounting(const std::string& date, const core::Pose& dimension) const;
};

/// ToF hand-eye calibration from frames of a chessboard fixed in the base frame, using the 3D
/// points rather than a pinhole model of the 176 x 144 image (the thesis found vision-only
/// hand-eye too coarse for it): measureTofBoard gives each view's board pose in metric units;
/// T_flange_tof is solved with every cv::calibrateHandEye method and with the joint least
/// squares over the mounting and the board pose (solveJointHandEye, from the best OpenCV
/// result), each with leave-one-out residuals. Frames without the board are skipped with the
/// reason. Fails with InvalidInput when the board's corner order would be ambiguous, fewer
/// than 3 frames are usable (listing the skipped ones), or the usable poses are degenerate
/// (checkPoseSet's message says which poses to add).
core::Result<TofHandEyeResult> calibrateTofHandEye(const std::vector<TofBoardFrame>& frames,
                                                   const TofHandEyeParams& params = {});

}  // namespace phenoarm::calib
