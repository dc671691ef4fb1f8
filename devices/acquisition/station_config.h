// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "core/session.h"
#include "devices/arm/safety_volume.h"
#include "devices/sim/scene.h"

/// The station an acquisition runs in: where the plant stands, the calibration in force and
/// the safety limits, all in one explicit value (the planner, the arm driver and the session
/// must agree on them).
namespace phenoarm::devices {

struct StationConfig {
  /// The stem base on the soil surface (pot axis), base frame, metres: the views look at a
  /// point above it.
  Eigen::Vector3d plant_base_base = Eigen::Vector3d::Zero();
  /// Written to session.json; calibration.T_flange_tof turns camera poses into flange poses.
  core::CalibrationInfo calibration;
  /// Checked by the planner (every view and the joint path to it) and by the arm driver
  /// (MelfaClientOptions::safety). safety.T_flange_camera must equal calibration.T_flange_tof.
  SafetyConfig safety;
  core::Workspace workspace;  ///< written to session.json for the pipeline's crop
};

/// Keep-out radius around the pot axis for the simulated plants: the widest V2..V5 plant of
/// seeds 1..100 reaches 0.404 m from the pot axis (leaf tips arch outwards), plus 6 mm. It
/// cannot be larger: the default views' camera stands 0.536 m from the axis, and the joint
/// paths between them (and from melfa-sim's power-up pose) bow inwards to 0.478 m for the
/// flange (50 mm clearance) and 0.479 m for the camera (60 mm clearance). A cylinder up to
/// 0.9 m is a crude shape for a plant whose widest leaves are its lowest.
inline constexpr double kSimPlantKeepOutRadiusM = 0.41;

/// The simulated scene the acquisition drives: SceneParams' defaults, whose 0.4 m pedestal
/// lets the RV-3SD model reach every default view (at 0.2 m the side views of the default
/// ViewArc are out of reach: their wrist centre lies 637 mm from the J2 axis, beyond 547 mm).
sim::SceneParams acquisitionSceneParams();

/// The station of a simulated scene (scene.h): the plant on the pot axis at the soil
/// surface, the thesis calibration (sim::simulatedCalibration), the crop box the simulator writes, and
/// a safety config made for this station rather than defaultSafetyConfig():
/// - flange and camera boxes: the thesis working volume (x -330..642, y -642..642,
///   z 0..859 mm; z >= 0 keeps both bodies at least the pedestal's height above the table);
/// - camera body at T_flange_tof (not 100 mm along z);
/// - keep-out cylinder on the pot axis, radius kSimPlantKeepOutRadiusM, from the table up to
///   0.9 m (above the arm's highest wrist point, so nothing passes over the plant).
StationConfig simulatedStationConfig(const sim::SceneParams& scene = acquisitionSceneParams());

}  // namespace phenoarm::devices
