// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_surface.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "core/types.h"
#include "devices/sim/leaf_blade.h"

namespace phenoarm::devices {
namespace {

/// Where the midrib point and the mesh's middle vertex may differ: float storage of the mesh.
constexpr double kLayoutToleranceM = 1e-5;

core::Error layoutError(int leaf, const std::string& why) {
  return core::makeError(core::ErrorCode::InvalidInput,
                         "Leaf " + std::to_string(leaf) +
                             " of the simulated plant is not laid out as sim::buildLeafBlade "
                             "makes it (" +
                             why + "); give SimPlantDslr a plant made by sim::generateMaizePlant.");
}

/// Fills surface_mm for leaf `truth`'s vertices first .. first + n * across (the tip).
core::Status mapLeaf(const sim::Mesh& mesh, const core::LeafTruth& truth, int first,
                     std::vector<Eigen::Vector2f>& surface_mm) {
  constexpr int across = sim::kPointsAcrossBlade, half = across / 2;
  const std::vector<Eigen::Vector3d>& midrib = truth.midrib_base;
  const int n = static_cast<int>(midrib.size()) - 1;
  if (n < 1) return layoutError(truth.index, "no midrib in the truth");
  if (first + n * across >= static_cast<int>(mesh.vertices.size()))
    return layoutError(truth.index, "fewer vertices than its midrib needs");
  double s = 0;
  for (int i = 0; i < n; ++i) {
    if (i > 0) s += (midrib[i] - midrib[i - 1]).norm();
    const int row = first + i * across;
    if ((mesh.vertices[row + half].cast<double>() - midrib[i]).norm() > kLayoutToleranceM)
      return layoutError(truth.index, "midrib point " + std::to_string(i) + " is no mesh vertex");
    surface_mm[row + half] = Eigen::Vector2f(static_cast<float>(s * 1e3), 0.0f);
    for (int side : {-1, 1}) {
      double d = 0;
      for (int j = half + side; j >= 0 && j < across; j += side) {
        d += (mesh.vertices[row + j] - mesh.vertices[row + j - side]).cast<double>().norm();
        surface_mm[row + j] =
            Eigen::Vector2f(static_cast<float>(s * 1e3), static_cast<float>(side * d * 1e3));
      }
    }
  }
  const int tip = first + n * across;
  if ((mesh.vertices[tip].cast<double>() - midrib.back()).norm() > kLayoutToleranceM)
    return layoutError(truth.index, "the tip is not the last vertex");
  s += (midrib[n] - midrib[n - 1]).norm();
  surface_mm[tip] = Eigen::Vector2f(static_cast<float>(s * 1e3), 0.0f);
  return core::Ok{};
}

}  // namespace

core::Result<SimPlantSurface> buildSimPlantSurface(const sim::MaizePlant& plant) {
  SimPlantSurface out;
  out.mesh = plant.mesh;
  out.truth = plant.truth;
  const sim::Mesh& mesh = out.mesh;
  const std::size_t nv = mesh.vertices.size();
  out.surface_mm.assign(nv, Eigen::Vector2f::Zero());

  // Each leaf's first vertex: the lowest index its triangles use.
  for (std::size_t k = 0; k < plant.truth.leaves.size(); ++k) {
    const core::LeafTruth& leaf = plant.truth.leaves[k];
    if (leaf.index != static_cast<int>(k) + 1)
      return layoutError(leaf.index, "the truth's leaves are not numbered 1, 2, ... in order");
    int first = std::numeric_limits<int>::max();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      if (mesh.labels[t] == core::leafLabel(leaf.index))
        first = std::min(first, mesh.triangles[t].minCoeff());
    if (first == std::numeric_limits<int>::max()) return layoutError(leaf.index, "no triangles");
    if (auto st = mapLeaf(mesh, leaf, first, out.surface_mm); !st) return st.error();
  }

  std::vector<Eigen::Vector3f> sum(nv, Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    // The unnormalised cross product weights each triangle by its area.
    const Eigen::Vector3f n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                  .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (int k = 0; k < 3; ++k) sum[t[k]] += n;
  }
  out.normals.resize(nv);
  for (std::size_t i = 0; i < nv; ++i)
    out.normals[i] = sum[i].norm() > 0 ? sum[i].normalized() : Eigen::Vector3f::UnitZ();
  return out;
}

core::Result<sim::MaizePlant> regenerateSimulatedPlant(const core::PlantTruth& truth,
                                                       std::uint64_t seed) {
  const int collared = truth.leaf_count - 1;  // plus the whorl leaf
  if (collared < 2 || collared > 5 ||
      truth.leaves.size() != static_cast<std::size_t>(truth.leaf_count))
    return core::makeError(
        core::ErrorCode::InvalidInput,
        "The plant's truth has " + std::to_string(truth.leaves.size()) + " leaves (leaf count " +
            std::to_string(truth.leaf_count) +
            "); simulated plants have 3 to 6 (stages V2..V5 and the whorl leaf).");
  sim::MaizePlantParams params;
  params.stage = static_cast<sim::GrowthStage>(collared);
  sim::MaizePlant plant = sim::generateMaizePlant(params, seed);
  // Where it stands moves the whole plant and changes nothing else (every shape is drawn
  // relative to the stem base), so one leaf base tells the shift.
  const Eigen::Vector3d shift =
      truth.leaves.front().base_base - plant.truth.leaves.front().base_base;
  if (shift.norm() > 0) {
    params.stem_base_base += shift;
    plant = sim::generateMaizePlant(params, seed);
  }
  for (std::size_t k = 0; k < truth.leaves.size(); ++k) {
    const core::LeafTruth &want = truth.leaves[k], &got = plant.truth.leaves[k];
    const double off = std::max({(want.base_base - got.base_base).norm(),
                                 (want.center_base - got.center_base).norm(),
                                 (want.tip_base - got.tip_base).norm()});
    if (off > kLayoutToleranceM) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "The plant of seed %llu is not the one of this truth: its leaf %d is %.1f mm "
                    "from the truth's; give the seed the session was simulated with.",
                    static_cast<unsigned long long>(seed), want.index, off * 1e3);
      return core::makeError(core::ErrorCode::InvalidInput, buf);
    }
  }
  return plant;
}

std::optional<std::uint64_t> seedOfSimulatedPlantId(const std::string& plant_id) {
  const std::string prefix = "SIM-";
  if (plant_id.size() <= prefix.size() || plant_id.compare(0, prefix.size(), prefix) != 0 ||
      plant_id.size() > prefix.size() + 19)  // at most 19 digits: no overflow
    return std::nullopt;
  std::uint64_t seed = 0;
  for (std::size_t i = prefix.size(); i < plant_id.size(); ++i) {
    if (plant_id[i] < '0' || plant_id[i] > '9') return std::nullopt;
    seed = seed * 10 + static_cast<std::uint64_t>(plant_id[i] - '0');
  }
  return seed;
}

core::Result<sim::MaizePlant> simulatedPlantOfSession(const core::PlantTruth& truth,
                                                      const std::string& plant_id) {
  const auto seed = truth.simulation_seed ? truth.simulation_seed : seedOfSimulatedPlantId(plant_id);
  if (!seed)
    return core::makeError(core::ErrorCode::InvalidInput,
                           "The simulated DSLR draws the simulated plant again from its seed, but "
                           "neither truth/truth.json (simulation_seed) nor the plant id \"" +
                               plant_id + "\" (SIM-<seed>) names one; use the replay or gphoto2 DSLR.");
  auto plant = regenerateSimulatedPlant(truth, *seed);
  if (!plant)
    return core::makeError(plant.error().code,
                           plant.error().message + " (seed " + std::to_string(*seed) + " of plant \"" +
                               plant_id + "\")");
  return plant;
}

}  // namespace phenoarm::devices
