// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/simulated_station.h"

namespace phenoarm::devices {

SimulatedStationWorld buildSimulatedStationWorld(const sim::SceneParams& scene,
                                                 sim::MaizePlantParams plant, std::uint64_t seed) {
  plant.stem_base_base = Eigen::Vector3d(scene.pot_center_xy.x(), scene.pot_center_xy.y(),
                                         sim::soilSurfaceHeight(scene));
  SimulatedStationWorld out;
  out.plant = sim::generateMaizePlant(plant, seed);
  out.world = sim::buildStationScene(scene);
  out.world.append(out.plant.mesh);
  return out;
}

}  // namespace phenoarm::devices
