// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "core/truth.h"
#include "devices/sim/maize_plant.h"
#include "devices/sim/mesh.h"

namespace phenoarm::devices {

/// The simulated plant as the simulated DSLR draws it: the plant's mesh (base frame, metres)
/// with, per vertex, a unit normal and the leaf's own surface coordinates, so that the leaf
/// texture follows the blade's bending and twist.
struct SimPlantSurface {
  sim::Mesh mesh;
  /// Per vertex, millimetres: x = arc length along the midrib from the leaf base, y = signed
  /// arc distance across the blade from the midrib (chords between the cross-section's mesh
  /// points). Zero on the stem.
  std::vector<Eigen::Vector2f> surface_mm;
  /// Per vertex: area-weighted mean of the adjacent triangles' normals (their winding, which
  /// is consistent within an organ), unit length.
  std::vector<Eigen::Vector3f> normals;
  core::PlantTruth truth;
};

/// Builds the surface of a generated plant. Leaf k's triangles (label core::leafLabel(k))
/// must use one contiguous block of vertices laid out as sim::buildLeafBlade makes them:
/// sim::kPointsAcrossBlade points per midrib sample from the base, the middle one on
/// truth.leaves[k-1].midrib_base, then the tip. Fails with InvalidInput naming the leaf
/// otherwise (a plant not made by sim::generateMaizePlant, or truth of another plant).
core::Result<SimPlantSurface> buildSimPlantSurface(const sim::MaizePlant& plant);

/// Generates again the plant that sim::generateMaizePlant made from `seed` and whose truth
/// is `truth` (e.g. a simulated session's truth/truth.json): the growth stage from the leaf
/// count (collared leaves plus the whorl leaf), the default stem tilt bound, standing where
/// the truth's leaves say. Fails with InvalidInput when the truth's leaf count is not of
/// a stage V2..V5, or when the regenerated leaves differ from the truth's by more than
/// 0.01 mm (another seed or other generator parameters: say which seed made the session).
core::Result<sim::MaizePlant> regenerateSimulatedPlant(const core::PlantTruth& truth,
                                                       std::uint64_t seed);

/// The seed of a simulated plant from its plant id, "SIM-<seed>" (what simulateSession and
/// `phenoarm-cli acquire` call an unnamed plant); nullopt for any other id.
std::optional<std::uint64_t> seedOfSimulatedPlantId(const std::string& plant_id);

/// The simulated plant of a session with truth `truth` and plant id `plant_id`, generated
/// again from truth.simulation_seed, else from a plant id SIM-<seed> (sessions recorded
/// before the truth kept its seed). InvalidInput, saying to use the replay or gphoto2 DSLR,
/// when neither names a seed; as regenerateSimulatedPlant otherwise.
core::Result<sim::MaizePlant> simulatedPlantOfSession(const core::PlantTruth& truth,
                                                      const std::string& plant_id);

}  // namespace phenoarm::devices
