// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_dslr.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "devices/sim/seeded_random.h"

namespace phenoarm::devices {

namespace {

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t k) {  // splitmix64 of the pair
  std::uint64_t x = seed ^ (k * 0x9E3779B97F4A7C15ull);
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

SimPlantDslr::SimPlantDslr(core::PlantTruth plant, DslrFlangePoseSource flange_pose,
                           SimPlantDslrOptions options)
    : plant_(std::move(plant)), flange_pose_(std::move(flange_pose)), options_(options) {}

SimLeafAppearance SimPlantDslr::leafAppearance(const core::PlantTruth& plant, int leaf_index,
                                               std::uint64_t seed, const SimLeafAppearance& look) {
  SimLeafAppearance a = look;
  a.seed = mixSeed(seed, static_cast<std::uint64_t>(leaf_index));
  a.infected = plant.infected.value_or(false);
  sim::SeededRandom rng(a.seed ^ 0xA5A5A5A5ull);
  const double factor = rng.uniform(0.8, 1.2);
  a.severity =
      a.infected ? std::clamp(plant.infection_severity.value_or(0.5) * factor, 0.0, 1.0) : 0.0;
  a.extent = 1.0;
  return a;
}

core::Result<DslrImage> SimPlantDslr::capture() {
  auto T_base_flange = flange_pose_();
  if (!T_base_flange) return T_base_flange.error();
  const core::Pose T_dslr_base = (*T_base_flange * options_.T_flange_dslr).inverse();
  const DslrIntrinsics K = options_.camera.intrinsics();

  // The leaf whose centre is in the image nearest the optical axis.
  const core::LeafTruth* seen = nullptr;
  double seen_off = std::numeric_limits<double>::infinity(), seen_depth = 0;
  const core::LeafTruth* nearest = nullptr;
  double nearest_off = std::numeric_limits<double>::infinity(), nearest_depth = 0;
  for (const core::LeafTruth& leaf : plant_.leaves) {
    const Eigen::Vector3d p = T_dslr_base * leaf.center_base;
    const double off = std::hypot(p.x(), p.y());
    if (p.z() > 0 && off < nearest_off) {
      nearest = &leaf;
      nearest_off = off;
      nearest_depth = p.z();
    }
    if (p.z() <= 0) continue;
    const double u = K.fx * p.x() / p.z() + K.cx, v = K.fy * p.y() / p.z() + K.cy;
    const bool inside = u >= 0 && u < K.width && v >= 0 && v < K.height;
    if (inside && off < seen_off) {
      seen = &leaf;
      seen_off = off;
      seen_depth = p.z();
    }
  }
  if (seen == nullptr) {
    char buf[240];
    if (nearest != nullptr)
      std::snprintf(buf, sizeof buf,
                    "The simulated DSLR sees no leaf centre in its image: the nearest, leaf %d, "
                    "is %.0f mm off the optical axis at %.0f mm; aim the camera at a leaf centre.",
                    nearest->index, nearest_off * 1e3, nearest_depth * 1e3);
    else
      std::snprintf(buf, sizeof buf,
                    "The simulated DSLR sees no leaf: every leaf centre is behind the camera.");
    return core::makeError(core::ErrorCode::Device, buf);
  }

  SimLeafAppearance shot = leafAppearance(plant_, seen->index, options_.seed, options_.look);
  const SimLeafAppearance leaf = shot;
  // A new shot of the same leaf: new lighting and noise, the same symptoms (as SimDslr).
  shot.seed = leaf.seed + 0x9E3779B97F4A7C15ull * shots_of_leaf_[seen->index]++;
  SimDslrCamera camera = options_.camera;
  camera.stand_off_m = seen_depth;
  DslrImage out;
  out.rgb = renderSimLeaf(camera, shot);
  out.metadata.camera = "sim";
  out.metadata.sequence = sequence_++;
  out.metadata.intrinsics = K;
  out.metadata.truth =
      DslrSimTruth{leaf.infected, leaf.severity, leaf.infected ? leaf.extent : 0.0, seen->index};
  return out;
}

}  // namespace phenoarm::devices
