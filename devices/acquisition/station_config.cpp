// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/station_config.h"

#include "devices/sim/session_simulator.h"

namespace phenoarm::devices {

sim::SceneParams acquisitionSceneParams() { return sim::SceneParams{}; }

StationConfig simulatedStationConfig(const sim::SceneParams& scene) {
  StationConfig s;
  const double soil = sim::soilSurfaceHeight(scene);
  s.plant_base_base = Eigen::Vector3d(scene.pot_center_xy.x(), scene.pot_center_xy.y(), soil);
  s.calibration = sim::simulatedCalibration(sim::TofCameraParams{});

  s.safety = defaultSafetyConfig();  // thesis boxes, clearances and override limit
  s.safety.T_flange_camera = s.calibration.T_flange_tof;
  s.safety.plant.centre_xy_m = scene.pot_center_xy;
  s.safety.plant.radius_m = kSimPlantKeepOutRadiusM;
  s.safety.plant.z_min_m = scene.table_height_m;
  s.safety.plant.z_max_m = 0.900;

  s.workspace = sim::workspaceAround(scene);
  return s;
}

}  // namespace phenoarm::devices
