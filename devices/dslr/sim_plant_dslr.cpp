// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_dslr.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "devices/dslr/sim_plant_raster.h"
#include "devices/sim/ray_caster.h"
#include "devices/sim/seeded_random.h"

namespace phenoarm::devices {

namespace {

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t k) {  // splitmix64 of the pair
  std::uint64_t x = seed ^ (k * 0x9E3779B97F4A7C15ull);
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

SimPlantSurface surfaceOrThrow(const sim::MaizePlant& plant) {
  auto s = buildSimPlantSurface(plant);
  if (!s) throw std::invalid_argument(s.error().message);
  return std::move(s.value());
}

/// Where a ray hit lies on the surface: the hit triangle's surface coordinates at the hit
/// point (barycentric in the triangle's plane).
Eigen::Vector2f surfaceAt(const SimPlantSurface& s, std::uint32_t triangle,
                          const Eigen::Vector3f& p) {
  const Eigen::Vector3i& t = s.mesh.triangles[triangle];
  const Eigen::Vector3f a = s.mesh.vertices[t[0]], b = s.mesh.vertices[t[1]],
                        c = s.mesh.vertices[t[2]];
  const Eigen::Vector3f n = (b - a).cross(c - a);
  const float nn = n.squaredNorm();
  const float wb = (p - a).cross(c - a).dot(n) / nn, wc = (b - a).cross(p - a).dot(n) / nn;
  return (1 - wb - wc) * s.surface_mm[t[0]] + wb * s.surface_mm[t[1]] + wc * s.surface_mm[t[2]];
}

int leafOfLabel(std::uint32_t label) {
  return core::isLeafLabel(label) ? static_cast<int>(label - core::kLabelLeafBase) : 0;
}

}  // namespace

SimPlantDslr::SimPlantDslr(const sim::MaizePlant& plant, DslrFlangePoseSource flange_pose,
                           SimPlantDslrOptions options)
    : surface_(surfaceOrThrow(plant)),
      caster_(std::make_unique<sim::RayCaster>(surface_.mesh)),
      flange_pose_(std::move(flange_pose)),
      options_(options) {
  for (const core::LeafTruth& leaf : surface_.truth.leaves) {
    const SimLeafAppearance a =
        leafAppearance(surface_.truth, leaf.index, options_.seed, options_.look);
    appearances_.push_back(a);
    SimLeafLook look;
    look.draws = drawSimLeaf(a);
    look.infected = a.infected;
    look.symptoms_until_mm = std::clamp(a.extent, 0.0, 1.0) * leaf.length_m * 1e3;
    looks_.push_back(look);
  }
}

SimPlantDslr::~SimPlantDslr() = default;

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
  const core::Pose T_base_dslr = *T_base_flange * options_.T_flange_dslr;
  const core::Pose T_dslr_base = T_base_dslr.inverse();
  const DslrIntrinsics K = options_.camera.intrinsics();
  const SimPlantFrame frame = rasterizeSimPlant(surface_, T_dslr_base, K);

  // What the optical axis meets, exactly (a pixel centre need not lie on it).
  const Eigen::Vector3f origin = T_base_dslr.translation().cast<float>();
  const Eigen::Vector3f axis = T_base_dslr.linear().col(2).cast<float>();
  const auto hit = caster_->intersect(origin, axis, static_cast<float>(kSimDslrNearM));
  int leaf_index = hit ? leafOfLabel(surface_.mesh.labels[hit->triangle]) : 0;
  double focus = hit ? hit->distance : 0.0;
  if (leaf_index == 0) {
    // The leaf seen nearest the image centre; focus there when the axis meets nothing.
    double best = std::numeric_limits<double>::infinity();
    for (int y = 0; y < K.height; ++y)
      for (int x = 0; x < K.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * K.width + x;
        const int leaf = leafOfLabel(frame.label[i]);
        const double d2 = (x - K.cx) * (x - K.cx) + (y - K.cy) * (y - K.cy);
        if (leaf == 0 || leaf > static_cast<int>(looks_.size()) || d2 >= best) continue;
        best = d2;
        leaf_index = leaf;
        if (!hit) focus = frame.depth[i];
      }
  }
  if (leaf_index == 0) {
    const core::LeafTruth* nearest = nullptr;
    double nearest_off = std::numeric_limits<double>::infinity(), nearest_depth = 0;
    for (const core::LeafTruth& leaf : surface_.truth.leaves) {
      const Eigen::Vector3d p = T_dslr_base * leaf.center_base;
      const double off = std::hypot(p.x(), p.y());
      if (p.z() > 0 && off < nearest_off) {
        nearest = &leaf;
        nearest_off = off;
        nearest_depth = p.z();
      }
    }
    char buf[260];
    if (nearest != nullptr)
      std::snprintf(buf, sizeof buf,
                    "The simulated DSLR sees no leaf in its image: the nearest leaf centre, leaf "
                    "%d, is %.0f mm off the optical axis at %.0f mm; aim the camera at a leaf "
                    "centre.",
                    nearest->index, nearest_off * 1e3, nearest_depth * 1e3);
    else
      std::snprintf(buf, sizeof buf,
                    "The simulated DSLR sees no leaf: every leaf centre is behind the camera.");
    return core::makeError(core::ErrorCode::Device, buf);
  }

  const SimLeafAppearance& leaf = appearances_[leaf_index - 1];
  // A new shot of the same leaf: new lighting and noise, the same leaf and symptoms.
  SimLeafAppearance shot_look = leaf;
  shot_look.seed = leaf.seed + 0x9E3779B97F4A7C15ull * shots_of_leaf_[leaf_index]++;
  SimPlantShot shot;
  shot.lighting = drawSimLeaf(shot_look);
  shot.focus_depth_m = focus;
  shot.light_dslr = options_.light_dslr;
  shot.ambient = options_.ambient;
  shot.max_blur_px = options_.max_blur_px;
  shot.noise_sigma = options_.look.noise_sigma;
  shot.noise_seed = sensorNoiseSeed(shot_look);

  DslrImage out;
  out.rgb = shadeSimPlantFrame(frame, options_.camera, looks_, shot);
  out.metadata.camera = "sim";
  out.metadata.sequence = sequence_++;
  out.metadata.intrinsics = K;
  DslrSimTruth truth;
  truth.infected = leaf.infected;
  truth.severity = leaf.severity;
  truth.extent = leaf.infected ? leaf.extent : 0.0;
  truth.leaf_index = leaf_index;
  if (hit && leafOfLabel(surface_.mesh.labels[hit->triangle]) == leaf_index) {
    const Eigen::Vector2f s = surfaceAt(surface_, hit->triangle, origin + hit->distance * axis);
    truth.axis_depth_m = hit->distance;
    truth.axis_along_from_centre_m =
        s.x() * 1e-3 - 0.5 * surface_.truth.leaves[leaf_index - 1].length_m;
    truth.axis_across_m = s.y() * 1e-3;
  }
  const auto in_view =
      std::count(frame.label.begin(), frame.label.end(), core::leafLabel(leaf_index));
  truth.leaf_pixel_share = static_cast<double>(in_view) / frame.label.size();
  out.metadata.truth = truth;
  return out;
}

}  // namespace phenoarm::devices
