// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "calibration/chessboard.h"
#include "core/types.h"

/// The board of the simulated station's ToF calibration: large squares, because the SR4000's
/// 176 x 144 pixels see about 3 mm per pixel at the working distance.
namespace phenoarm::calib {

/// 5 x 4 inner corners of 40 mm (6 x 5 squares, 240 x 200 mm, with a half-square margin
/// 280 x 240 mm): at 0.55 m a square spans 16 ToF pixels, and board and margin stay inside the
/// SR4000's 0.44 x 0.34 m field of view at the rolls (15 deg: 333 x 304 mm) and tilts (20 deg)
/// the ToF plan uses. One count odd, one even, so the corner order is unambiguous.
ChessboardSpec simTofCalibrationBoard();

/// Where that board stands, T_base_board: centred where the DSLR's board stands
/// (simCalibrationBoardPose: (150, -300, -250) mm, face tilted 10 deg towards the arm), so that
/// the views the ToF needs stay within the arm's reach and away from the plant.
core::Pose simTofCalibrationBoardPose();

/// Camera to board-centre distance of the ToF views, metres: the farthest at which all twelve
/// views of the calibrate command's plan are reachable (at 0.6 m the keep-out around the plant
/// and the joint limits refuse one or two).
inline constexpr double kTofBoardDistanceM = 0.55;

}  // namespace phenoarm::calib
