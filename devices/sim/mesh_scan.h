// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/session.h"
#include "core/types.h"
#include "devices/sim/mesh.h"
#include "devices/sim/session_simulator.h"

namespace phenoarm::devices::sim {

/// A session scanned in memory: what runPipeline reads, with the truth label images.
struct MeshScan {
  core::LoadedSession session;  ///< manifest (calibration, workspace, view poses) and views
  std::vector<core::LabelImage> labels;  ///< per view, as truth/view_NN_labels.pcd
};

/// Scans a plant given as a mesh (base frame, metres, standing on the soil surface at the pot
/// axis, see soilSurfaceHeight) in the station of `params.scene` from the views of
/// `params.views` with the camera of `params.camera`, as simulateSession does for a generated
/// plant (params.plant is not used), but in memory and from exact poses (no controller
/// rounding). The manifest has the default flange-camera calibration and a working volume of
/// +-0.4 m around the pot axis from 3 cm under the soil to 0.9 m above it. Deterministic in
/// `seed`. `id` names the session.
MeshScan scanMeshInStation(const Mesh& plant_mesh_base, const SimulatedSessionParams& params,
                           std::uint64_t seed, const std::string& id);

}  // namespace phenoarm::devices::sim
