// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "core/types.h"

namespace phenoarm::calib {

/// The corners of one board view: measured in the sensor frame, matched to the board model.
struct BoardCornerView {
  core::Pose T_base_flange;
  std::vector<Eigen::Vector3d> corners_sensor;  ///< metres, sensor frame
  std::vector<Eigen::Vector3d> corners_board;   ///< the same corners in the board frame
};

/// What solveJointHandEye found.
struct JointHandEyeResult {
  core::Pose T_flange_sensor = core::Pose::Identity();
  core::Pose T_base_board = core::Pose::Identity();
  double rms_mm = 0;  ///< RMS corner distance in the base frame at the solution
  int iterations = 0;
};

/// Hand-eye and board pose together, as the board stands still in the base frame: minimises
/// sum over views i and corners j of |T_base_flange_i * X * c_ij - B * m_ij|^2 over X =
/// T_flange_sensor and B = T_base_board (the "AX = YB" robot-world form, Zhuang et al. 1994,
/// solved here directly on the 3D corners instead of on poses). Levenberg-Marquardt on the 12
/// pose parameters, each pose updated by a right-multiplied small motion, numeric Jacobian
/// (central differences). Starts from `X0` and the mean board pose it implies. Every corner
/// counts equally: in-plane (from the ray) and depth (from the plane fit) errors are both about
/// a millimetre for the ToF, so no weighting.
JointHandEyeResult solveJointHandEye(const std::vector<BoardCornerView>& views,
                                     const core::Pose& X0);


}  // namespace phenoarm::calib
