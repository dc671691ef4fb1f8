// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>

#include "core/types.h"
#include "devices/arm/rv3sd_kinematics.h"
#include "devices/arm/safety_volume.h"

/// Whether the arm may take a flange target: the checks the view planner and the DSLR leaf
/// targeting share.
namespace phenoarm::devices {

/// Why a target cannot be taken.
enum class ViewProblem {
  None,
  OutOfReach,  ///< no IK branch reaches the wrist centre
  JointLimit,  ///< branches reach it, but each needs a joint beyond its limit
  SafetyBox,   ///< the flange or the camera leaves its safe working volume
  KeepOut,     ///< the flange or the camera enters the plant's keep-out cylinder
};

/// "out of reach", "joint limit", "safety box", "keep-out".
const char* viewProblemName(ViewProblem p);

/// The outcome of a check: the problem kind, the message, and the joints chosen when it passed.
struct TargetVerdict {
  ViewProblem problem = ViewProblem::None;
  std::string message;
  std::optional<JointVector> joints;
};

/// Keep-out, then the safety boxes, of one flange target (no IK).
TargetVerdict checkTargetSafety(const SafetyConfig& safety, const core::Pose& T_base_flange);

/// The safety checks, then inverse kinematics within the joint limits: passes with the
/// solution nearest `from` (each joint's change weighted by its travel time).
TargetVerdict checkFlangeTarget(const SafetyConfig& safety, const core::Pose& T_base_flange,
                                const JointVector& from);

/// The first unsafe point of the joint-linear path (from, to] sampled every 2 degrees, with
/// the fraction of the way in `at_fraction`; None when the whole path is safe.
TargetVerdict checkJointPath(const SafetyConfig& safety, const JointVector& from, const JointVector& to,
                             double& at_fraction);

}  // namespace phenoarm::devices
