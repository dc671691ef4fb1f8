// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "devices/acquisition/flange_target_check.h"
#include "devices/arm/rv3sd_kinematics.h"
#include "devices/arm/safety_volume.h"

namespace phenoarm::calib {

/// One board view of the calibration plan as a flange target.
struct CalibrationMove {
  int index = 0;             ///< in the view plan (names the image, "view_<index>")
  core::Pose T_base_flange;  ///< T_base_dslr * T_flange_dslr_nominal^-1
  std::optional<devices::JointVector> joints;  ///< chosen solution when reachable
  std::string reason;                          ///< why it is skipped; empty when reachable
};

/// The moves in the order the arm takes them, and the views it cannot take.
struct CalibrationMoves {
  std::vector<CalibrationMove> order;
  std::vector<CalibrationMove> skipped;
};

/// Turns camera poses T_base_dslr into flange targets through the nominal mounting and orders
/// them greedily: from `start`, the next is the remaining view nearest in joint time whose
/// target passes checkFlangeTarget (station safety: flange and ToF body), whose DSLR body
/// (`T_flange_dslr_nominal`, same clearance) is inside the boxes and outside the keep-out, and
/// whose joint path is safe for both bodies. Views no order reaches are skipped with the
/// reason from the last position tried. Pure: nothing is sent to the arm.
CalibrationMoves planCalibrationMoves(const std::vector<core::Pose>& T_base_dslr,
                                      const core::Pose& T_flange_dslr_nominal,
                                      const devices::SafetyConfig& safety,
                                      const devices::JointVector& start);

}  // namespace phenoarm::calib
