// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "core/types.h"

namespace phenoarm::calib {

/// Where to put the camera for board images.
struct ViewPlanParams {
  int count = 12;              ///< number of views
  double distance_m = 0.5;     ///< camera to board centre
  double max_tilt_deg = 30.0;  ///< view direction off the board normal, largest
  double max_roll_deg = 25.0;  ///< turn about the optical axis, largest
};

/// Camera poses T_base_camera looking at `target_base` (the board centre) from above, for a
/// board whose face normal in the base frame is `up_base` (the camera looks along -up_base).
/// The first view is straight above; the others walk around the normal (golden-angle azimuths)
/// with tilts cycling through 1/3, 2/3 and 1 of max_tilt_deg and alternating rolls, so relative
/// motions rotate about many different axes, as hand-eye calibration needs.
std::vector<core::Pose> planBoardViews(const Eigen::Vector3d& target_base,
                                       const Eigen::Vector3d& up_base,
                                       const ViewPlanParams& params = {});

}  // namespace phenoarm::calib
