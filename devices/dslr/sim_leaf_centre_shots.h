// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "core/image8.h"
#include "core/result.h"
#include "core/types.h"
#include "devices/dslr/sim_plant_surface.h"

namespace phenoarm::devices {

/// Where the DSLR is for an ideal leaf image of a simulated plant, from the plant's truth (no
/// arm, no measured skeleton): the optical axis against the true surface normal at the
/// leaf's centre (midrib midpoint by arc length, truth center_base's definition), the camera
/// `standoff_m` out along that normal on its upper side (normal z >= 0; the upright whorl
/// leaf's normal is horizontal, either side), image y along the midrib tangent there, so that
/// image x runs across the blade as with dslrPoseAtLeaf. The normal is the surface's vertex
/// normal (buildSimPlantSurface) at the midrib vertex nearest the centre.
/// Returns T_base_dslr, base frame, metres; InvalidInput when the surface has no leaf
/// `leaf_index` (1-based) or its midrib has fewer than 2 points.
core::Result<core::Pose> simDslrPoseAtTrueLeafCentre(const SimPlantSurface& surface, int leaf_index,
                                                     double standoff_m = 0.20);

/// The fewest leaves a generated plant has (V2: two collared leaves and the whorl leaf).
inline constexpr int kFewestSimPlantLeaves = 3;

/// One capture of simulatePlantLeafShots.
struct SimPlantLeafShot {
  int leaf = 0;         ///< 1-based from the top: 1 = the plant's highest leaf (the whorl)
  int leaf_index = 0;   ///< the plant's leaf numbering, bottom to top
  int day = 0;          ///< 1-based capture of that leaf
  double severity = 0;  ///< of the aimed leaf (SimPlantDslr::leafAppearance), 0 if healthy
  /// The leaf the camera's metadata truth says is in view (the one the optical axis meets,
  /// else the one nearest the image centre): another than leaf_index when a leaf hides it.
  int leaf_in_view = 0;
  core::Image8 rgb;
};

/// Ideal leaf images of a simulated plant, as the station would take them: the plant
/// sim::generateMaizePlant makes from `plant_seed` (default parameters, the seed's stage)
/// with its infection set to `infected` and `severity` (what leafAppearance then varies per
/// leaf), seen by a SimPlantDslr (appearance seed `appearance_seed`, default optics) placed by
/// simDslrPoseAtTrueLeafCentre at 200 mm on each of its top `leaves` leaves, `days` captures
/// each (new lighting and noise every shot). InvalidInput when the plant has fewer than
/// `leaves` leaves; the camera's Device error when a leaf is not in view.
core::Result<std::vector<SimPlantLeafShot>> simulatePlantLeafShots(std::uint64_t plant_seed,
                                                                   bool infected, double severity,
                                                                   std::uint64_t appearance_seed,
                                                                   int leaves, int days);

}  // namespace phenoarm::devices
