// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_calibration_board.h"

#include "calibration/sim_board_dslr.h"

namespace phenoarm::calib {

ChessboardSpec simTofCalibrationBoard() {
  ChessboardSpec b;
  b.inner_cols = 5;
  b.inner_rows = 4;
  b.square_m = 0.040;
  b.margin_squares = 0.5;
  return b;
}

core::Pose simTofCalibrationBoardPose() {
  // Same orientation and centre as the DSLR board; only the origin (the first inner corner)
  // moves with the larger board.
  const core::Pose dslr = simCalibrationBoardPose();
  const cv::Point3d cd = simCalibrationBoard().centre(), ct = simTofCalibrationBoard().centre();
  core::Pose T = dslr;
  T.translation() =
      dslr * Eigen::Vector3d(cd.x, cd.y, cd.z) - dslr.linear() * Eigen::Vector3d(ct.x, ct.y, ct.z);
  return T;
}

}  // namespace phenoarm::calib
