// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "calibration/chessboard.h"
#include "core/result.h"
#include "core/types.h"

namespace phenoarm::calib {

/// Settings of measureTofBoard.
struct TofBoardViewParams {
  /// The 176 x 144 amplitude image is enlarged this many times before detection, so that
  /// detectBoardCorners' 23 px sub-pixel window spans less than half a square (a 40 mm square
  /// at 0.55 m is 16 ToF pixels, 48 enlarged).
  int upsample = 3;
  /// Board points farther than this many RMS from the fitted plane are dropped and the plane
  /// refitted (twice): mixed pixels and outliers.
  double plane_outlier_rms = 3.0;
  /// Fewer valid points on the board than this: the board is too small or too far to use.
  int min_plane_points = 300;
};

/// The board in one ToF frame.
struct TofBoardView {
  cv::Mat amplitude8;  ///< the amplitude image the corners were found in (8-bit, sensor size)
  /// Inner corners in ToF pixel coordinates (column, row; pixel centres at integers), in
  /// canonical order (ChessboardSpec); only those whose 3D position could be measured.
  std::vector<cv::Point2f> corners_px;
  std::vector<int> corner_index;             ///< index of each in ChessboardSpec::objectPoints()
  std::vector<Eigen::Vector3d> corners_tof;  ///< corner ray meets the board plane, metres
  Eigen::Vector3d plane_normal_tof = Eigen::Vector3d::UnitZ();  ///< unit, towards the camera
  double plane_offset_m = 0;                                    ///< plane: normal . p + offset = 0
  int plane_points = 0;     ///< points the final plane was fitted to
  double plane_rms_mm = 0;  ///< their RMS distance to it (about the range noise)
  core::Pose T_tof_board = core::Pose::Identity();  ///< rigid fit of the board to corners_tof
  double corner_fit_rms_mm = 0;  ///< RMS distance of the fitted board corners to corners_tof
};

/// The amplitude image as 8-bit grey: scaled so the 99th percentile of valid amplitudes is 240
/// (the 1/d^2 fall-off makes absolute levels depend on distance); invalid pixels are 0. Fails
/// with InvalidInput for a cloud that is not organised or has no amplitude.
core::Result<cv::Mat> amplitudeImage8(const core::Cloud& cloud);

/// Measures the board pose in the ToF frame from one organised frame, in metric units without
/// intrinsics: the chessboard's inner corners are found in the amplitude image (sub-pixel); a
/// plane is fitted (least squares, outliers dropped) to the 3D points inside the board's squares;
/// each corner's ray, interpolated bilinearly from the unit directions of its four neighbouring
/// pixels' xyz (range noise moves a point along its ray, so directions are noise-free), is
/// intersected with the plane; and the board model is fitted to those corners (Kabsch 1976).
/// Much less noisy than reading a corner's own xyz: the plane averages thousands of ranges.
/// Fails with NotFound when the board is not found in the amplitude image, InvalidInput when
/// too few board points or corners are valid.
core::Result<TofBoardView> measureTofBoard(const core::Cloud& cloud, const ChessboardSpec& board,
                                           const TofBoardViewParams& params = {});

/// The rigid transform T with T * model[i] closest to measured[i] in least squares (Kabsch
/// 1976 / Umeyama 1991 without scale). Needs at least three non-collinear pairs.
core::Pose fitRigid(const std::vector<Eigen::Vector3d>& model,
                    const std::vector<Eigen::Vector3d>& measured);

}  // namespace phenoarm::calib
