// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>

#include "core/types.h"
#include "devices/sim/leaf_blade.h"
#include "devices/sim/maize_plant.h"

namespace phenoarm::devices::testing {

constexpr double kFlatLeafWidthM = 0.040;  ///< over the first 90 % of its length
inline const Eigen::Vector3d kFlatLeafCentre(0.60, 0.0, 0.10);

/// One flat, level blade along +x, 300 mm long and kFlatLeafWidthM wide up to 90 % of its
/// length (then pointed), its centre at kFlatLeafCentre, built by buildLeafBlade (so its mesh
/// is laid out as the generator's): no droop, fold, roll, twist or wave, so every leaf
/// pixel's depth and surface coordinates (x - base x, y) follow from the camera pose alone.
inline sim::MaizePlant flatLeafPlant(bool infected, double severity) {
  sim::LeafBladeShape s;
  s.base_base = kFlatLeafCentre - Eigen::Vector3d(0.15, 0, 0);
  s.length_m = 0.30;
  s.max_width_m = kFlatLeafWidthM;
  s.base_width_fraction = 1.0;
  s.widest_at = 0.9;
  s.insertion_elevation_rad = 0;
  s.droop_rad = 0;
  s.fold_rad = 0;
  const sim::LeafBlade blade = sim::buildLeafBlade(s, core::leafLabel(1));
  sim::MaizePlant p;
  p.mesh = blade.mesh;
  core::LeafTruth t;
  t.index = 1;
  t.midrib_base = blade.midrib_base;
  t.length_m = s.length_m;
  t.width_m = kFlatLeafWidthM;
  t.base_base = blade.midrib_base.front();
  t.tip_base = blade.midrib_base.back();
  t.center_base = kFlatLeafCentre;
  p.truth.leaf_count = 1;
  p.truth.leaves.push_back(t);
  p.truth.infected = infected;
  p.truth.infection_severity = severity;
  return p;
}

/// The camera pose at `eye` looking at `target`, image x along `x_hint` (made normal to the
/// axis), image y = axis x image x (down in the image).
inline core::Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& x_hint) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = (x_hint - x_hint.dot(z) * z).normalized();
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace phenoarm::devices::testing
