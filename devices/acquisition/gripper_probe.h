// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>

#include "core/plant_traits.h"
#include "core/types.h"
#include "devices/acquisition/flange_target_check.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/rv3sd_kinematics.h"

/// Where the arm puts the gripper to probe a leaf centre (approach, touch, retreat along the
/// surface normal), and whether it can.
namespace phenoarm::devices {

/// The gripper mounting simulated sessions record (sim::simulatedCalibration): the TCP 150 mm
/// out along the flange z axis, axes parallel to the flange's. The thesis gives no drawing
/// value for its gripper, so this is the default only where nothing is calibrated in
/// simulation; the CLI requires a real mounting for sessions of the real station.
core::Pose simulatedFlangeGripper();

/// Stem keep-out radius used when no plant traits are given: the simulated stems are at most
/// about 20 mm thick at the base, plus 10 mm for the stem's tilt and the leaf collars.
inline constexpr double kProbeDefaultStemKeepOutRadiusM = 0.02;

struct GripperProbeOptions {
  /// The gripper's mounting (calibration T_flange_gripper).
  core::Pose T_flange_gripper = simulatedFlangeGripper();
  double approach_m = 0.05;   ///< the approach pose, this far out along the normal
  double retreat_m = 0.08;    ///< the retreat pose, this far out along the normal
  double roll_step_deg = 30;  ///< rotations about the approach axis tried, both ways to 180
  /// When no roll works along the normal, the approach axis is tilted from the normal by
  /// tilt_step_deg steps up to this (0: strictly along the normal, as the issue asks first),
  /// towards the arm first, then in tilt_azimuths directions around the normal. The TCP still
  /// lands on the leaf centre; only the direction the fingers come from changes.
  double max_tilt_deg = 30;
  double tilt_step_deg = 15;
  int tilt_azimuths = 8;
  /// When the upper side is refused, try the same approaches from the underside (-normal):
  /// the fingers straddle the blade either way, and an upright leaf's upper side often faces
  /// the stem.
  bool allow_underside = true;
  /// Sphere about the TCP for the safety checks: the open fingertips (not the leaf, which the
  /// fingertips must reach).
  double gripper_clearance_m = 0.015;
  /// The straight approach and retreat are checked (IK on the approach's branch, joint limits,
  /// safety volume) at samples this far apart, as the controller's MVS checks its path.
  double line_step_m = 0.005;
  /// Replaces the station's plant-wide keep-out, which contains every leaf: for probing only
  /// the stem (and the whorl above it) is kept out, e.g. probeKeepOut(station, traits). Unset:
  /// the station's cylinder with radius kProbeDefaultStemKeepOutRadiusM.
  std::optional<KeepOutCylinder> keep_out;
  /// Lowest z (base frame) of the flange and gripper bodies. The station's boxes keep both
  /// above z = 0 (the arm's pedestal top), but the leaves hang below it, down to the soil.
  /// Unset: the station's soil surface (plant_base_base.z()).
  std::optional<double> min_body_z_m;
};

/// The keep-out for probing one measured plant: a cylinder on the station's pot axis, as wide
/// as the measured stem plus 10 mm (kProbeDefaultStemKeepOutRadiusM when the diameter is
/// unknown), from the station keep-out's bottom to 20 mm above the plant's highest point (the
/// station keep-out's top when the height is unknown). Leaves other than the probed one are
/// not kept out: the gripper's way to a lower leaf past upper ones is not checked.
KeepOutCylinder probeKeepOut(const StationConfig& station, const core::PlantTraits& traits);

/// The safety config the planner checks and the arm driver must be given for probing
/// (MelfaClientOptions::safety): the station's, with the gripper as the second body (at
/// T_flange_gripper, gripper_clearance_m), the probe keep-out and both boxes' floor lowered to
/// min_body_z_m.
SafetyConfig probeSafetyConfig(const StationConfig& station, const GripperProbeOptions& options);

/// The gripper frame for a leaf frame, offset_m out along the normal: tool z along -normal
/// (pointing into the leaf, as the DSLR's optical axis does), x along the leaf frame's x (the
/// triangle normal, across the midrib) turned by roll_rad about the normal. Offset 0 puts the
/// TCP on the leaf centre.
core::Pose gripperPoseAtLeaf(const LeafTargetFrame& leaf, double offset_m, double roll_rad = 0);

/// As gripperPoseAtLeaf, with the approach along `approach_dir` (unit, on the normal's side)
/// instead of the normal: tool z = -approach_dir, x = the leaf frame's x made orthogonal to it,
/// turned by roll_rad, origin offset_m out along approach_dir.
core::Pose gripperPoseAlong(const LeafTargetFrame& leaf, const Eigen::Vector3d& approach_dir,
                            double offset_m, double roll_rad = 0);

/// The thesis's equation 3.7 in our naming: the flange target that puts the gripper frame at
/// T_base_gripper, T_base_flange = T_base_gripper * T_flange_gripper^-1.
core::Pose flangeForGripper(const core::Pose& T_base_gripper, const core::Pose& T_flange_gripper);

/// A probe of one leaf: three flange targets and their joints.
struct GripperProbePlan {
  int leaf_index = 0;
  core::Pose T_base_gripper = core::Pose::Identity();  ///< at the touch: TCP on the leaf centre
  core::Pose T_base_flange_approach = core::Pose::Identity();
  core::Pose T_base_flange_touch = core::Pose::Identity();
  core::Pose T_base_flange_retreat = core::Pose::Identity();
  std::optional<JointVector> approach_joints, touch_joints, retreat_joints;
  double roll_deg = 0;
  double tilt_deg = 0;          ///< of the approach axis from the normal (0: along the normal)
  double tilt_azimuth_deg = 0;  ///< direction of the tilt about the normal; 0 = towards the arm
  bool underside = false;       ///< approached from the leaf's underside (-normal)
  Eigen::Vector3d approach_dir = Eigen::Vector3d::UnitZ();  ///< unit, leaf centre to approach
  ViewProblem problem = ViewProblem::None;  ///< of the chosen pose, or of the nominal one
  std::string reason;                       ///< empty when reachable
  int poses_tried = 0;                      ///< (tilt, roll) pairs tried
  bool reachable() const { return problem == ViewProblem::None; }
};

/// Tries the nominal roll (0), then every roll step both ways, along the normal; then the same
/// rolls for each tilt (options.max_tilt_deg), then all of these from the underside
/// (options.allow_underside). For each pose: the approach
/// pose (checkFlangeTarget from start_joints, then the joint path to it), then the straight
/// line to the touch pose and the straight line from it to the retreat pose, sampled every
/// line_step_m (IK on the approach's structure flags within the joint limits, and the safety
/// checks of probeSafetyConfig at every sample). Unreachable: the nominal pose's problem and a
/// reason naming the leaf, its centre, the step that failed and the check.
GripperProbePlan planGripperProbe(const StationConfig& station, const LeafTargetFrame& leaf,
                                  int leaf_index, const JointVector& start_joints,
                                  const GripperProbeOptions& options = {});

}  // namespace phenoarm::devices
