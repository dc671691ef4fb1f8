// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "calibration/calibration_store.h"
#include "calibration/chessboard.h"
#include "calibration/pose_set_check.h"
#include "core/result.h"
#include "core/types.h"

namespace phenoarm::calib {

/// One board image and the arm pose it was taken from.
struct BoardImage {
  std::string name;          ///< for messages, e.g. the file name
  cv::Mat image;             ///< 8-bit grey or BGR
  core::Pose T_base_flange;  ///< as the controller reported it
};

/// Settings of calibrateDslrHandEye.
struct DslrHandEyeParams {
  ChessboardSpec board;
  /// Images whose variance of the Laplacian is below this are too blurred to use. A simulated
  /// board at 1500 x 1000 px scores about 160, the same blurred by sigma 12 px about 1. Sensor
  /// noise raises the score, so this is a first screen; detection failing is the second.
  double min_laplacian_variance = 20.0;
  PoseSetCheckParams pose_check;
};

/// An image that was not used, and why.
struct SkippedImage {
  std::string name;
  std::string reason;
};

/// The hand-eye result of one OpenCV method.
struct HandEyeMethodResult {
  std::string method;  ///< "tsai", "park", "horaud", "andreff", "daniilidis"
  /// Empty when the method solved; otherwise OpenCV's complaint (e.g. a rotation that cannot be
  /// normalised), and the numbers below are meaningless.
  std::string failure;
  core::Pose T_flange_dslr = core::Pose::Identity();
  /// Leave-one-out: for each image k, X is solved without k; the board pose in the base frame
  /// from image k (T_base_flange_k * X * T_dslr_board_k) is compared with the mean of the
  /// others'. RMS over k of the board-centre distance (mm) and rotation angle (degrees).
  double loo_translation_rms_mm = 0;
  double loo_rotation_rms_deg = 0;
  /// Same comparison with X from all images, each image against the mean of all.
  double spread_translation_rms_mm = 0;
  double spread_rotation_rms_deg = 0;
  double solve_ms = 0;  ///< wall time of the solve from all images (for benchmarks)
};

/// Everything calibrateDslrHandEye found.
struct DslrHandEyeResult {
  DslrIntrinsics intrinsics;  ///< from cv::calibrateCamera
  double reprojection_rms_px = 0;
  std::vector<std::string> used;  ///< names of the images used, in input order
  std::vector<SkippedImage> skipped;
  std::vector<core::Pose> T_dslr_board;      ///< per used image (solvePnP with the intrinsics)
  std::vector<HandEyeMethodResult> methods;  ///< one per OpenCV method, in OpenCV's order
  /// Index into methods of the solved one with the lowest leave-one-out score: translation RMS
  /// plus rotation RMS times the mean camera-to-board distance (both in mm at the board).
  std::size_t best = 0;

  /// The best method's mounting as the calibration store keeps it.
  MountingCalibration bestMounting(const std::string& date) const;
};

/// Variance of the Laplacian of the grey image: a sharpness score (Pech-Pacheco et al. 2000).
double laplacianVariance(const cv::Mat& image);

/// Finds the board's inner corners with sub-pixel accuracy, in canonical order (corner 0 is the
/// one whose outer diagonal square is black, see ChessboardSpec). Empty when not found.
std::vector<cv::Point2f> detectBoardCorners(const cv::Mat& grey, const ChessboardSpec& board);

/// DSLR intrinsics and hand-eye calibration (AX = XB) from board images at known arm poses:
/// detect the board (skipping images where it is not found or that are too blurred), estimate
/// intrinsics (cv::calibrateCamera), solve each board pose (cv::solvePnP), then solve
/// T_flange_dslr with every cv::calibrateHandEye method and report leave-one-out residuals.
/// A method OpenCV throws on is kept with its failure text. Fails with InvalidInput when the
/// board's corner order would be ambiguous (see ChessboardSpec), when fewer than 3 images are
/// usable (listing the skipped ones), when the usable poses are degenerate (checkPoseSet's
/// message says which poses to add), or when no method solved.
core::Result<DslrHandEyeResult> calibrateDslrHandEye(const std::vector<BoardImage>& images,
                                                     const DslrHandEyeParams& params = {});

}  // namespace phenoarm::calib
