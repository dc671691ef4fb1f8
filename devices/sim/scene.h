// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// The station around the plant: a table, a pot filled with soil, a wall behind.
///
/// Coordinates: the robot base frame, metres. +z up, +x from the arm towards the plant,
/// +y completing a right-handed frame; the table top is the plane z = table_height_m,
/// the pot stands on it, the wall is the plane x = wall_x_m beyond the plant.
struct SceneParams {
  /// Table top z in the base frame: the arm stands on a pedestal 0.4 m above the plant's
  /// table, so that it reaches all three default views that look down at the plant
  /// (session_simulator.h; at -0.2 m the side views' wrist centre is 90 mm out of reach).
  double table_height_m = -0.40;
  Eigen::Vector2d pot_center_xy{0.80, 0.0};
  double pot_height_m = 0.15;
  double pot_top_radius_m = 0.075;     ///< outer radius at the rim
  double pot_bottom_radius_m = 0.055;  ///< outer radius on the table
  double soil_below_rim_m = 0.01;      ///< soil surface this far below the pot rim
  double wall_x_m = 1.35;              ///< a vertical wall at this x, facing the arm
};

/// Thickness of the pot wall (horizontal), metres.
constexpr double kPotWallThicknessM = 0.003;

/// Soil surface height (z, base frame) for these params: the rim height
/// (table_height_m + pot_height_m) minus soil_below_rim_m. The soil's bumps (at most
/// 1.5 mm) vanish within 15 mm of the pot axis, so a plant there stands on this height.
double soilSurfaceHeight(const SceneParams& params);

/// Inner radius of the pot wall at height z (base frame), metres.
double potInnerRadiusAt(const SceneParams& params, double z);

/// Builds the table, pot, soil and wall, all labelled core::kLabelBackground, with
/// reflectivities of grey laminate (table 0.45), dark plastic (pot 0.3), moist soil (0.2)
/// and a white wall (0.8). The table and the wall span y in [-3, 3] m, the table x from
/// -0.6 m to the wall, the wall z up to 2.5 m above the table: enough to fill the image
/// background of cameras 0.6 to 0.8 m in front of the pot looking down at it at 15 to 45 deg
/// from azimuths -35..35 deg. Normals face up (table, soil, rim), out of the pot, into
/// the pot's inner wall, and -x (wall). Deterministic (the soil bumps are fixed sines).
Mesh buildStationScene(const SceneParams& params);

}  // namespace phenoarm::devices::sim
