// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/result.h"
#include "core/session.h"
#include "core/types.h"
#include "devices/sim/maize_plant.h"
#include "devices/sim/scene.h"
#include "devices/sim/tof_camera_sim.h"

namespace phenoarm::devices::sim {

/// What simulated sessions record as their calibration: the thesis's dimension-method
/// mountings (core/thesis_mountings.h), a gripper 150 mm along the flange axis, and the
/// camera's image size.
core::CalibrationInfo simulatedCalibration(const TofCameraParams& camera);

/// The working volume simulated sessions record: a box 0.8 m across around the pot axis,
/// from 30 mm below the soil to 0.9 m above it, and the table height.
core::Workspace workspaceAround(const SceneParams& scene);

/// Where the simulated views look from: an arc around the plant at a distance and elevation.
/// The defaults are reachable by an RV-3SD standing 0.4 m above the plant's table (see
/// SceneParams) and chosen by bench-error-breakdown: seen from the thesis's 15 degrees,
/// near-horizontal blades appear a quarter of their width wide, so a sixth of each leaf's
/// tapering tip and many lower leaves were lost; from 40 degrees they show most of their top.
struct ViewArc {
  double distance_m = 0.70;
  /// Above the horizontal. With the SR4000's 34.6 degree vertical field of view at 0.7 m this
  /// and the look-at height frame the soil at the stem base up to about 0.5 m above it.
  double elevation_deg = 40.0;
  /// Right to left, seen from the arm, over the thesis's 70 degrees. The thesis took 3
  /// views; 5 see the narrow lower blades and the second leaf of a V2 seedling from more
  /// angles (bench-pipeline --plants 320, robust method: leaf count exact 87.2 -> 90.0 %,
  /// held-out seed 20000 89.7 -> 92.2 %) for the same arm travel.
  std::vector<double> azimuths_deg{-35.0, -17.5, 0.0, 17.5, 35.0};
  double look_at_height_m = 0.27;  ///< above the soil surface
};

/// Everything one simulated session is made from.
struct SimulatedSessionParams {
  MaizePlantParams plant;
  SceneParams scene;
  TofCameraParams camera;
  ViewArc views;
  std::string plant_id;  ///< empty: "SIM-<seed>"
};

/// Camera poses T_base_tof on the arc, looking at the plant, image x horizontal.
std::vector<core::Pose> planViewArc(const Eigen::Vector3d& target_base, const ViewArc& arc);

/// Generates a plant from `seed`, renders every view and writes a complete session
/// (views, truth with label images, session.json last). Returns the session folder, a new
/// folder under `out_root`. Same params and seed give the same bytes, apart from the
/// creation time and id, which are taken from `created_utc` (ISO 8601).
core::Result<std::filesystem::path> simulateSession(const SimulatedSessionParams& params,
                                                    std::uint64_t seed,
                                                    const std::filesystem::path& out_root,
                                                    const std::string& created_utc,
                                                    core::Progress& progress);

}  // namespace phenoarm::devices::sim
