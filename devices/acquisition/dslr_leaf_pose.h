// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>

#include "core/thesis_mountings.h"
#include "core/types.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/acquisition/station_config.h"
#include "devices/acquisition/flange_target_check.h"
#include "devices/arm/rv3sd_kinematics.h"

/// Where the arm puts the DSLR to image a leaf centre, and whether it can.
namespace phenoarm::devices {

struct DslrPoseOptions {
  /// The thesis's dimension-method mounting; callers with a calibration pass their own.
  core::Pose T_flange_dslr = core::thesisFlangeDslr();
  double standoff_m = 0.20;        ///< the thesis's fixed distance to the leaf centre
  double min_standoff_m = 0.18;    ///< focus range tried when the nominal pose is refused
  double max_standoff_m = 0.25;
  double standoff_step_m = 0.01;
  double roll_step_deg = 30;       ///< rotations about the normal tried, both ways to 180
  double camera_clearance_m = 0.06;  ///< DSLR body sphere for the safety check
  /// Replaces the station's plant keep-out for the leaf approach (the plant-wide cylinder
  /// contains every leaf); unset: the station's.
  std::optional<KeepOutCylinder> keep_out;
  /// When no pose along the normal is taken: the optical axis tilted from the normal towards
  /// tilt_towards_base by tilt_step_deg, then twice that, up to max_tilt_deg, each with every
  /// stand-off and roll. Still aimed at the centre, seen obliquely (foreshortened by cos tilt).
  /// A leaf over the pot beyond the arm's reach is then imaged from the arm's side. 0: off.
  double max_tilt_deg = 0;
  double tilt_step_deg = 10;
  Eigen::Vector3d tilt_towards_base{0.0, 0.0, 0.6};  ///< e.g. above the arm base
};

/// The DSLR pose for a leaf frame: optical axis (camera z) along -normal, the camera
/// standoff_m out along the normal, image x along the leaf frame's x (the triangle normal)
/// turned by roll_rad about the normal.
core::Pose dslrPoseAtLeaf(const LeafTargetFrame& leaf, double standoff_m, double roll_rad = 0);

/// As dslrPoseAtLeaf with the viewing direction (centre to camera) tilted from the normal by
/// tilt_rad towards `towards_base`, in the plane of the normal and that point; image x is the
/// leaf frame's x made orthogonal to the axis, then rolled. Empty when the point lies on the
/// normal (no direction to tilt in) and tilt_rad is not 0.
std::optional<core::Pose> dslrPoseAtLeafTilted(const LeafTargetFrame& leaf, double standoff_m,
                                               double roll_rad, double tilt_rad,
                                               const Eigen::Vector3d& towards_base);

/// A DSLR pose chosen for a leaf.
struct DslrLeafPose {
  core::Pose T_base_dslr = core::Pose::Identity();
  core::Pose T_base_flange = core::Pose::Identity();  ///< T_base_dslr * T_flange_dslr^-1
  double standoff_m = 0;
  double roll_deg = 0;
  double tilt_deg = 0;  ///< of the optical axis from the normal
  ViewProblem problem = ViewProblem::None;  ///< of the chosen pose, or of the nominal one
  std::string reason;                       ///< empty when reachable
  std::optional<JointVector> joints;        ///< nearest start_joints by joint travel time
  int poses_tried = 0;
  bool reachable() const { return problem == ViewProblem::None; }
};

/// Tries the nominal pose (options.standoff_m, no roll), then every roll step at that
/// stand-off, then the other stand-offs of the focus range nearest first, then (with
/// max_tilt_deg) all of these at each tilt. Each pose is
/// checked against the station's keep-out (or options.keep_out), its safety boxes with the
/// DSLR as the camera body (checkSafeTarget), and inverse kinematics within the joint limits
/// (allIkSolutions). The joint path from start_joints is not checked yet. Unreachable: the
/// nominal pose's problem and a reason naming the leaf, the check and the range tried.
DslrLeafPose planDslrLeafPose(const StationConfig& station, const LeafTargetFrame& leaf,
                              const JointVector& start_joints, const DslrPoseOptions& options = {});

}  // namespace phenoarm::devices
