// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_leaf_centre_shots.h"

#include <algorithm>
#include <limits>
#include <string>

#include "devices/acquisition/dslr_leaf_pose.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/dslr/sim_plant_dslr.h"
#include "devices/sim/maize_plant.h"

namespace phenoarm::devices {

core::Result<core::Pose> simDslrPoseAtTrueLeafCentre(const SimPlantSurface& surface, int leaf_index,
                                                     double standoff_m) {
  const core::LeafTruth* leaf = nullptr;
  for (const auto& l : surface.truth.leaves)
    if (l.index == leaf_index) leaf = &l;
  if (leaf == nullptr || leaf->midrib_base.size() < 2) {
    return makeError(core::ErrorCode::InvalidInput,
                     "The simulated plant has no leaf " + std::to_string(leaf_index) +
                         " with a midrib (it has " + std::to_string(surface.truth.leaves.size()) +
                         " leaves): image one of those.");
  }
  const Eigen::Vector3d centre = polylineMidpoint(leaf->midrib_base);
  // The midrib points are mesh vertices of the leaf: the nearest one carries the normal, the
  // midrib segment around it the tangent.
  const auto& m = leaf->midrib_base;
  std::size_t k = 0;
  for (std::size_t i = 1; i < m.size(); ++i)
    if ((m[i] - centre).norm() < (m[k] - centre).norm()) k = i;
  const Eigen::Vector3d along =
      (m[std::min(k + 1, m.size() - 1)] - m[k > 0 ? k - 1 : 0]).normalized();
  const std::uint32_t label = core::leafLabel(leaf_index);
  double nearest = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  for (std::size_t t = 0; t < surface.mesh.triangles.size(); ++t) {
    if (surface.mesh.labels[t] != label) continue;
    for (int c = 0; c < 3; ++c) {
      const int v = surface.mesh.triangles[t][c];
      const double d = (surface.mesh.vertices[v].cast<double>() - m[k]).norm();
      if (d < nearest) nearest = d, normal = surface.normals[v].cast<double>().normalized();
    }
  }
  if (normal.z() < 0) normal = -normal;
  Eigen::Vector3d y = along - along.dot(normal) * normal;
  if (y.norm() < 1e-9) y = normal.unitOrthogonal();
  y.normalize();
  LeafTargetFrame frame;
  frame.T_base_leaf.linear().col(0) = y.cross(normal);
  frame.T_base_leaf.linear().col(1) = y;
  frame.T_base_leaf.linear().col(2) = normal;
  frame.T_base_leaf.translation() = centre;
  frame.triangle_normal = frame.T_base_leaf.linear().col(0);
  return dslrPoseAtLeaf(frame, standoff_m);
}

core::Result<std::vector<SimPlantLeafShot>> simulatePlantLeafShots(std::uint64_t plant_seed,
                                                                   bool infected, double severity,
                                                                   std::uint64_t appearance_seed,
                                                                   int leaves, int days) {
  sim::MaizePlantParams params;
  params.stage = sim::growthStageForSeed(plant_seed);
  sim::MaizePlant plant = sim::generateMaizePlant(params, plant_seed);
  plant.truth.infected = infected;
  plant.truth.infection_severity = infected ? severity : 0.0;
  const int top = plant.truth.leaf_count;
  if (leaves > top) {
    return makeError(core::ErrorCode::InvalidInput,
                     "Simulated plant " + std::to_string(plant_seed) + " has " +
                         std::to_string(top) + " leaves, fewer than the " + std::to_string(leaves) +
                         " asked for: image fewer leaves.");
  }
  auto surface = buildSimPlantSurface(plant);
  if (!surface) return surface.error();
  SimPlantDslrOptions options;
  options.seed = appearance_seed;
  core::Pose T_base_flange = core::Pose::Identity();
  SimPlantDslr camera(
      plant, [&T_base_flange]() -> core::Result<core::Pose> { return T_base_flange; }, options);
  std::vector<SimPlantLeafShot> shots;
  for (int l = 0; l < leaves; ++l) {
    const int index = top - l;
    auto T_base_dslr = simDslrPoseAtTrueLeafCentre(*surface, index);
    if (!T_base_dslr) return T_base_dslr.error();
    T_base_flange = *T_base_dslr * options.T_flange_dslr.inverse();
    // The aimed leaf's, even when another leaf hides it (as the imaging's label would be).
    const double leaf_severity =
        SimPlantDslr::leafAppearance(plant.truth, index, appearance_seed, options.look).severity;
    for (int d = 0; d < days; ++d) {
      auto shot = camera.capture();
      if (!shot) return shot.error();
      const int in_view = shot->metadata.truth ? shot->metadata.truth->leaf_index.value_or(0) : 0;
      shots.push_back({l + 1, index, d + 1, leaf_severity, in_view, std::move(shot->rgb)});
    }
  }
  return shots;
}

}  // namespace phenoarm::devices
