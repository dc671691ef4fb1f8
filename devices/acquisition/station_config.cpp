// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/station_config.h"

#include "devices/sim/session_simulator.h"

namespace phenoarm::devices {

namespace {

// Same values as the session simulator writes (session_simulator.cpp), so acquired and
// simulated sessions of the simulated station carry one calibration and one crop box.
core::CalibrationInfo simulatedCalibration() {
  core::CalibrationInfo c;
  c.T_flange_tof = sim::defaultFlangeTof();
  c.T_flange_dslr = core::Pose::Identity();
  c.T_flange_dslr.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  c.T_flange_dslr.translation() = Eigen::Vector3d(5.213, 11.129, 106.025) * 1e-3;
  c.T_flange_gripper = core::Pose::Identity();
  c.T_flange_gripper.translation() = Eigen::Vector3d(0, 0, 0.150);
  const sim::TofCameraParams camera;
  c.tof_intrinsics.width = camera.width;
  c.tof_intrinsics.height = camera.height;
  c.source = "simulation: thesis dimension method (bracket drawing)";
  return c;
}

}  // namespace

sim::SceneParams acquisitionSceneParams() { return sim::SceneParams{}; }

StationConfig simulatedStationConfig(const sim::SceneParams& scene) {
  StationConfig s;
  const double soil = sim::soilSurfaceHeight(scene);
  s.plant_base_base = Eigen::Vector3d(scene.pot_center_xy.x(), scene.pot_center_xy.y(), soil);
  s.calibration = simulatedCalibration();

  s.safety = defaultSafetyConfig();  // thesis boxes, clearances and override limit
  s.safety.T_flange_camera = s.calibration.T_flange_tof;
  s.safety.plant.centre_xy_m = scene.pot_center_xy;
  s.safety.plant.radius_m = kSimPlantKeepOutRadiusM;
  s.safety.plant.z_min_m = scene.table_height_m;
  s.safety.plant.z_max_m = 0.900;

  s.workspace.table_height_m = scene.table_height_m;
  s.workspace.crop_min_base =
      Eigen::Vector3d(scene.pot_center_xy.x() - 0.40, scene.pot_center_xy.y() - 0.40, soil - 0.03);
  s.workspace.crop_max_base =
      Eigen::Vector3d(scene.pot_center_xy.x() + 0.40, scene.pot_center_xy.y() + 0.40, soil + 0.90);
  return s;
}

}  // namespace phenoarm::devices
