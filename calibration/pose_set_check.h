// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "core/result.h"
#include "core/types.h"

namespace phenoarm::calib {

/// Thresholds of checkPoseSet.
struct PoseSetCheckParams {
  double min_rotation_deg = 5.0;      ///< a relative motion rotating less counts as a translation
  double min_axis_spread_deg = 10.0;  ///< rotation axes closer than this count as one axis
};

/// Checks that arm poses (T_base_flange) can determine a hand-eye transform (AX = XB).
/// AX = XB has a unique solution only when at least two relative motions rotate about
/// non-parallel axes (Tsai & Lenz 1989). Fails with InvalidInput when there are fewer than 3
/// poses, when no pair of poses differs by more than min_rotation_deg in orientation (pure
/// translations), or when all rotations share one axis; the message says which poses to add.
core::Status checkPoseSet(const std::vector<core::Pose>& T_base_flange,
                          const PoseSetCheckParams& params = {});

}  // namespace phenoarm::calib
