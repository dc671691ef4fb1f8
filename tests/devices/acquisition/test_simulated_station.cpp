// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/simulated_station.h"

#include <gtest/gtest.h>

#include <cmath>

#include "devices/acquisition/station_config.h"

namespace phenoarm::devices {
namespace {

TEST(SimulatedStationWorld, PlantStandsOnThePotAxisAtTheSoil) {
  const sim::SceneParams scene = acquisitionSceneParams();
  sim::MaizePlantParams params;
  params.stem_base_base = Eigen::Vector3d(5, 5, 5);  // ignored: the plant goes into the pot
  const SimulatedStationWorld w = buildSimulatedStationWorld(scene, params, 7);
  float lowest = 1e9f;
  for (const Eigen::Vector3f& v : w.plant.mesh.vertices) lowest = std::min(lowest, v.z());
  // The stem base sits on the soil surface (the tube may dip a few mm into it).
  EXPECT_NEAR(lowest, sim::soilSurfaceHeight(scene), 0.01);
  EXPECT_GT(w.world.triangles.size(), w.plant.mesh.triangles.size());  // station added
}

TEST(SimulatedStationWorld, KeepOutRadiusHoldsEveryPlant) {
  // kSimPlantKeepOutRadiusM was chosen from seeds 1..100; a fresh sample of every stage must
  // stay inside it (the check adds the bodies' clearance on top).
  const sim::SceneParams scene = acquisitionSceneParams();
  const StationConfig station = simulatedStationConfig(scene);
  double widest = 0;
  for (int stage = 2; stage <= 5; ++stage) {
    for (std::uint64_t seed = 1000; seed < 1010; ++seed) {
      sim::MaizePlantParams params;
      params.stage = static_cast<sim::GrowthStage>(stage);
      const SimulatedStationWorld w = buildSimulatedStationWorld(scene, params, seed);
      for (const Eigen::Vector3f& v : w.plant.mesh.vertices) {
        widest = std::max(
            widest, std::hypot(v.x() - scene.pot_center_xy.x(), v.y() - scene.pot_center_xy.y()));
        EXPECT_LT(v.z(), station.safety.plant.z_max_m);
      }
    }
  }
  EXPECT_LT(widest, station.safety.plant.radius_m);
}

}  // namespace
}  // namespace phenoarm::devices
