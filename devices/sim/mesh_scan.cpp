// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/mesh_scan.h"

#include "core/thesis_mountings.h"

#include "devices/sim/scene.h"
#include "devices/sim/tof_camera_sim.h"

namespace phenoarm::devices::sim {

MeshScan scanMeshInStation(const Mesh& plant_mesh_base, const SimulatedSessionParams& params,
                           std::uint64_t seed, const std::string& id) {
  Mesh world = buildStationScene(params.scene);
  world.append(plant_mesh_base);
  const TofCameraSim camera(world, params.camera);

  MeshScan scan;
  core::SessionManifest& m = scan.session.manifest;
  m.id = id;
  m.plant.id = id;
  m.calibration.T_flange_tof = core::thesisFlangeTof();
  m.calibration.tof_intrinsics.width = params.camera.width;
  m.calibration.tof_intrinsics.height = params.camera.height;
  m.calibration.source = "simulation: thesis dimension method (bracket drawing)";
  const double soil = soilSurfaceHeight(params.scene);
  const Eigen::Vector2d& pot = params.scene.pot_center_xy;
  m.workspace.table_height_m = params.scene.table_height_m;
  m.workspace.crop_min_base = Eigen::Vector3d(pot.x() - 0.40, pot.y() - 0.40, soil - 0.03);
  m.workspace.crop_max_base = Eigen::Vector3d(pot.x() + 0.40, pot.y() + 0.40, soil + 0.90);

  const Eigen::Vector3d target(pot.x(), pot.y(), soil + params.views.look_at_height_m);
  const core::Pose T_tof_flange = m.calibration.T_flange_tof.inverse();
  std::uint64_t view_seed = seed;
  for (const core::Pose& T_base_tof : planViewArc(target, params.views)) {
    view_seed =
        view_seed * 6364136223846793005ULL + 1442695040888963407ULL;  // a new stream per view
    TofFrame frame = camera.render(T_base_tof, view_seed);
    core::ViewRecord view;
    view.file = "views/view_" + std::to_string(m.views.size()) + ".pcd";
    view.T_base_flange = T_base_tof * T_tof_flange;
    m.views.push_back(view);
    scan.session.views.push_back(std::move(frame.cloud));
    scan.labels.push_back(std::move(frame.labels));
  }
  return scan;
}

}  // namespace phenoarm::devices::sim
