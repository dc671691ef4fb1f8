// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "core/types.h"

namespace phenoarm::core {

/// A pose as the controller reports it: X, Y, Z in mm, A, B, C in degrees.
struct ControllerPose {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double a_deg = 0, b_deg = 0, c_deg = 0;
};

/// T_base_flange from a controller pose, with R = Rz(C) * Ry(B) * Rx(A) and metres inside.
Pose poseFromController(const ControllerPose& p);

/// The controller pose (XYZ mm, ABC deg) of a rigid T_base_flange; the inverse of
/// poseFromController, choosing B in [-90, 90] degrees and A, C in [-180, 180]. At B = +-90
/// (gimbal lock), where only A - C or A + C is defined, it returns C = 0. The angles always
/// rebuild the rotation to rounding error, also next to the gimbal lock.
ControllerPose controllerFromPose(const Pose& T_base_flange);

/// Parses "X;550.00;Y;-300.00;Z;400.00;A;180.00;B;0.00;C;90.00" (the session format's
/// controller_pose string). Fails with InvalidInput naming the first bad field.
Result<ControllerPose> parseControllerPoseString(std::string_view text);

/// Formats a controller pose as "X;...;Y;...;Z;...;A;...;B;...;C;..." with two decimals.
std::string formatControllerPoseString(const ControllerPose& p);

/// The 16 numbers of the 4x4 matrix, row-major, translation in metres.
std::array<double, 16> poseToRowMajor(const Pose& T);

/// A pose from 16 row-major numbers. Fails with InvalidInput when the matrix is not a rigid
/// transform (rotation not orthonormal within `tolerance`, determinant not +1, last row not
/// 0 0 0 1, or a non-finite value); the message says which.
Result<Pose> poseFromRowMajor(const std::array<double, 16>& m, double tolerance = 1e-4);

/// Mean of rigid poses (not empty): mean translation, rotation from the sign-aligned quaternion
/// mean (good for the small spreads of calibration residuals).
Pose meanRigidPose(const std::vector<Pose>& poses);

}  // namespace phenoarm::core
