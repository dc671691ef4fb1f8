// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "core/result.h"
#include "core/types.h"

/// The station's safety limits, checked on every target before it is sent to the arm.
namespace phenoarm::devices {

/// An axis-aligned box in the robot base frame, metres.
struct SafetyBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

/// A vertical cylinder in the base frame nothing may enter (the plant and its pot), metres.
struct KeepOutCylinder {
  Eigen::Vector2d centre_xy_m = Eigen::Vector2d::Zero();
  double radius_m = 0;
  double z_min_m = 0;
  double z_max_m = 0;
};

/// Safe working volume for the flange and the mounted camera, the plant keep-out and the
/// speed limit. Each body is a sphere of its clearance radius around its frame origin: the
/// sphere must lie inside its box and outside the cylinder.
struct SafetyConfig {
  SafetyBox flange_box;
  SafetyBox camera_box;
  core::Pose T_flange_camera = core::Pose::Identity();  ///< the mounted camera
  double flange_clearance_m = 0.05;                     ///< about the flange plate's radius
  double camera_clearance_m = 0.06;                     ///< about half the SR4000 housing
  KeepOutCylinder plant;
  int max_override_percent = 30;  ///< highest OVRD the program may set
};

/// Station defaults. Boxes: the thesis working volume (rv3sd-kinematics.md §4), x -330..642,
/// y -642..642, z 0..859 mm, for both bodies. Plant: the thesis puts it 550-800 mm in front of
/// the base, so a cylinder centred at x = 675 mm, radius 125 mm, from the table (z = 0) to
/// 900 mm (above the arm's highest wrist point, 859 mm, so nothing passes over the plant).
/// Camera 100 mm out along the flange z axis. Override at most 30 % while commissioning.
SafetyConfig defaultSafetyConfig();

/// Ok when the boxes are non-empty, the radii and clearances non-negative and finite, and
/// 1 <= max_override_percent <= 100; else InvalidInput saying which value to fix.
core::Status validateSafetyConfig(const SafetyConfig& config);

/// Checks a target T_base_flange: flange and camera spheres inside their boxes and outside
/// the plant cylinder. A refused target is an InvalidInput error naming the body, the limit and
/// the position in mm; it is never clamped.
core::Status checkSafeTarget(const SafetyConfig& config, const core::Pose& T_base_flange);

/// Checks a speed override (percent) against 1..max_override_percent.
core::Status checkSafeOverride(const SafetyConfig& config, int override_percent);

}  // namespace phenoarm::devices
