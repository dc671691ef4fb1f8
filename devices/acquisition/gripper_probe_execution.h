// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <chrono>

#include "core/progress.h"
#include "core/result.h"
#include "core/types.h"
#include "devices/acquisition/gripper_probe.h"
#include "devices/arm/arm.h"

/// Runs a planned leaf probe on the arm: open, approach, touch, close, open, retreat.
namespace phenoarm::devices {

struct ProbeRunOptions {
  /// The gripper's mounting the plan was made with (reads the reached TCP back).
  core::Pose T_flange_gripper = simulatedFlangeGripper();
  /// How long the closed gripper holds the leaf before it opens again.
  std::chrono::milliseconds hold{0};
};

/// What the arm did.
struct ProbeExecution {
  /// T_base_flange read back from the controller at the touch, before the gripper closed.
  core::Pose T_base_flange_reached = core::Pose::Identity();
  /// The gripper frame the arm really brought to the leaf: reached flange * T_flange_gripper.
  core::Pose T_base_gripper_reached = core::Pose::Identity();
};

/// Probes one leaf on `arm` (connected, servo on): gripper open (checked by read-back), joint
/// move to the approach pose, straight move (MVS) along the normal to the touch pose, read the
/// reached pose, close (checked), hold, open (checked), straight move out to the retreat pose.
/// The structure flags of the plan's joints are sent with each move.
/// Failures are values: InvalidInput for an unreachable plan (its reason) without moving;
/// the arm's error, prefixed with the step, otherwise; Device when the gripper does not report
/// the state it was set to. Cancelled: progress.cancelled() is checked before every step, and
/// Arm::requestStop() (any thread) stops a running move. A cancellation or failure after the
/// gripper closed on the leaf first opens it again (the leaf is let go, the arm does not move)
/// and says so. Call from the arm's thread.
core::Result<ProbeExecution> executeGripperProbe(Arm& arm, const GripperProbePlan& plan,
                                                 core::Progress& progress,
                                                 const ProbeRunOptions& options = {});

}  // namespace phenoarm::devices
