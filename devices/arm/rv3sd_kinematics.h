// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/types.h"

/// Forward and inverse kinematics of the Mitsubishi RV-3SD (rv3sd-kinematics.md). Joint angles
/// in radians with ARTE's zero (q = 0: upper arm vertical, forearm horizontal); the limits of
/// the ARTE table are applied to that zero. Poses are T_base_flange in metres.
namespace phenoarm::devices {

/// Joint angles J1..J6, radians.
using JointVector = std::array<double, 6>;

/// Joint limits and maximum speeds [ARTE], radians and radians/second.
struct JointLimits {
  JointVector min_rad, max_rad, max_speed_rad_s;
};
/// The RV-3SD table of rv3sd-kinematics.md §3.
const JointLimits& rv3sdJointLimits();

/// The MELFA structure flags. Their sign conventions are simulator-defined (not confirmed in
/// any source): Right = the wrist centre in front of J1 (shoulder branch q1 = atan2(Wy, Wx)),
/// Above = ARTE's elbow branch 1 ("elbow up", q3 < pi - phi), NonFlip = q5 >= 0 (w = +1).
struct ArmConfiguration {
  bool right = true;
  bool above = true;
  bool non_flip = true;
  std::array<int, 6> turns{};  ///< FL2: whole turns added to the (-pi, pi] angle, per joint

  int fl1() const { return (right ? 4 : 0) | (above ? 2 : 0) | (non_flip ? 1 : 0); }
  /// FL2 as a signed 4-bit nibble per joint, J1 in the lowest nibble.
  int fl2() const;
  static ArmConfiguration fromFlags(int fl1, int fl2);
  bool sameBranch(const ArmConfiguration& o) const {
    return right == o.right && above == o.above && non_flip == o.non_flip;
  }
};

/// T_base_flange of a joint vector (standard DH of §1).
core::Pose forwardKinematics(const JointVector& q);

/// The flags a joint vector has (the inverse of the branch choice in solveIk).
ArmConfiguration configurationOf(const JointVector& q);

/// Why an inverse-kinematics request failed.
enum class IkFailure { None, Unreachable, JointLimit, NoSuchConfiguration };

/// Result of solveIk: q when failure == None, else the reason in words.
struct IkSolution {
  JointVector q{};
  IkFailure failure = IkFailure::None;
  std::string message;
  bool ok() const { return failure == IkFailure::None; }
};

/// Solves the closed-form IK (§5) for the branch and turns given by `config`, then checks the
/// joint limits. Unreachable: no branch reaches the wrist centre. NoSuchConfiguration: other
/// branches exist but not this one (e.g. a Flip asked at the wrist singularity). JointLimit:
/// the branch exists but a joint is out of range (the message names it).
IkSolution solveIk(const core::Pose& T_base_flange, const ArmConfiguration& config);

/// solveIk as a Result (InvalidInput with the same message).
core::Result<JointVector> inverseKinematics(const core::Pose& T_base_flange,
                                            const ArmConfiguration& config);

/// Every solution within the joint limits (up to 8 branches; J6 also tried one turn either
/// way), each rebuilding the pose to 1e-9.
std::vector<JointVector> allIkSolutions(const core::Pose& T_base_flange);

/// Ok when every joint is within its limit, else InvalidInput naming the first that is not.
core::Status checkJointLimits(const JointVector& q);

}  // namespace phenoarm::devices
