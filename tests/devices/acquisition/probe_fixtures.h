// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Shared by the gripper probe tests: a station the gripper can reach and a level leaf.

#include <gtest/gtest.h>

#include "core/plant_traits.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/melfa_controller_sim.h"

namespace phenoarm::devices::testing_probe {

/// The simulated station with the pot 0.45 m in front of the arm (the scan station's 0.8 m
/// is beyond the gripper's reach): flat leaves around it can be probed from above.
inline StationConfig probingStation() {
  sim::SceneParams scene = acquisitionSceneParams();
  scene.pot_center_xy = Eigen::Vector2d(0.45, 0.0);
  return simulatedStationConfig(scene);
}

/// A level leaf frame (normal up, x = +y of base) centred at `centre`, built through
/// leafTargetFrame from a 0.2 m midrib along +x arched upwards.
inline LeafTargetFrame levelLeaf(const Eigen::Vector3d& centre) {
  core::LeafTraits leaf;
  leaf.index = 1;
  for (int i = 0; i <= 10; ++i) {
    const double s = -0.1 + 0.02 * i;
    leaf.skeleton_base.push_back(centre + Eigen::Vector3d(s, 0, 0.02 * (1 - 100 * s * s)));
  }
  leaf.center_normal_base = Eigen::Vector3d::UnitZ();
  LeafFrameOptions centred;  // the plain skeleton midpoint: no end-bias correction
  centred.base_overshoot_m = 0;
  centred.tip_shortfall_m = 0;
  auto f = leafTargetFrame(leaf, centred);
  EXPECT_TRUE(f) << f.error().message;
  return *f;
}

/// melfa-sim's power-up joints, where every test run starts.
inline JointVector powerUpJoints() {
  return MelfaSimOptions{}.start_joints;
}

}  // namespace phenoarm::devices::testing_probe
