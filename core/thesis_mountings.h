// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "core/types.h"

/// The thesis's "dimension method" sensor mountings, taken from the bracket drawings: the
/// defaults of the calibration store, the simulator and the leaf targeting.
namespace phenoarm::core {

/// The nearest rotation to `m` in the Frobenius norm (SVD, U * V^T with the sign fixed so the
/// determinant is +1). Used for transforms typed in from drawings, which are rounded.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m);

/// T_flange_tof: rotation rows [-0.9998 0.0174 -0.0006; -0.0175 -0.9992 0.0349; 0 0.0349
/// 0.9994], translation [-30.69 -69.03 120.96] mm. The printed rows are rounded to four
/// decimals and not exactly orthonormal, so the rotation is their nearest rotation.
Pose thesisFlangeTof();

/// T_flange_dslr: rotation diag(-1, -1, 1), translation [5.213 11.129 106.025] mm.
Pose thesisFlangeDslr();

}  // namespace phenoarm::core
