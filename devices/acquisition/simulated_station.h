// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

#include "devices/sim/maize_plant.h"
#include "devices/sim/mesh.h"
#include "devices/sim/scene.h"

namespace phenoarm::devices {

/// The simulated world a SimTofCamera looks at: the station with a generated plant in its pot.
struct SimulatedStationWorld {
  sim::MaizePlant plant;  ///< mesh and truth (written to the session's truth/)
  sim::Mesh world;        ///< station and plant, base frame
};

/// Generates the plant of `seed` standing on the pot axis at the soil surface (whatever
/// `plant.stem_base_base` says), as simulateSession does, and adds the station around it.
SimulatedStationWorld buildSimulatedStationWorld(const sim::SceneParams& scene,
                                                 sim::MaizePlantParams plant, std::uint64_t seed);

}  // namespace phenoarm::devices
