// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/flange_target_check.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace phenoarm::devices {

namespace {

/// Path samples at most this far apart in any joint: 2 degrees moves the camera at most
/// about 30 mm at the arm's full reach, well inside the 60 mm camera clearance.
constexpr double kPathStepRad = 2.0 * core::kRadPerDeg;

/// Why no IK solution within the limits exists: a joint limit when some branch reaches the
/// wrist centre, else out of reach.
TargetVerdict ikFailure(const core::Pose& T_base_flange) {
  std::string first_message;
  for (int fl1 = 7; fl1 >= 0; --fl1) {
    const IkSolution s = solveIk(T_base_flange, ArmConfiguration::fromFlags(fl1, 0));
    if (s.failure == IkFailure::JointLimit) return {ViewProblem::JointLimit, s.message, {}};
    if (first_message.empty()) first_message = s.message;
  }
  return {ViewProblem::OutOfReach, first_message, {}};
}

JointVector nearestSolution(const std::vector<JointVector>& solutions, const JointVector& from) {
  const JointLimits& lim = rv3sdJointLimits();
  double best = 1e300;
  JointVector chosen = solutions.front();
  for (const JointVector& q : solutions) {
    double cost = 0;
    for (std::size_t i = 0; i < 6; ++i) cost += std::fabs(q[i] - from[i]) / lim.max_speed_rad_s[i];
    if (cost < best) {
      best = cost;
      chosen = q;
    }
  }
  return chosen;
}

}  // namespace

const char* viewProblemName(ViewProblem p) {
  switch (p) {
    case ViewProblem::None:
      return "reachable";
    case ViewProblem::OutOfReach:
      return "out of reach";
    case ViewProblem::JointLimit:
      return "joint limit";
    case ViewProblem::SafetyBox:
      return "safety box";
    case ViewProblem::KeepOut:
      return "keep-out";
  }
  return "?";
}

TargetVerdict checkTargetSafety(const SafetyConfig& safety, const core::Pose& T_base_flange) {
  // The keep-out alone (boxes opened wide) tells the two kinds of refusal apart without
  // reading the message.
  SafetyConfig keep_out_only = safety;
  for (SafetyBox* b : {&keep_out_only.flange_box, &keep_out_only.camera_box}) {
    b->min_m = Eigen::Vector3d::Constant(-1e3);
    b->max_m = Eigen::Vector3d::Constant(1e3);
  }
  if (auto s = checkSafeTarget(keep_out_only, T_base_flange); !s) return {ViewProblem::KeepOut, s.error().message, {}};
  if (auto s = checkSafeTarget(safety, T_base_flange); !s) return {ViewProblem::SafetyBox, s.error().message, {}};
  return {};
}

TargetVerdict checkFlangeTarget(const SafetyConfig& safety, const core::Pose& T_base_flange,
                                const JointVector& from) {
  TargetVerdict v = checkTargetSafety(safety, T_base_flange);
  if (v.problem != ViewProblem::None) return v;
  const std::vector<JointVector> solutions = allIkSolutions(T_base_flange);
  if (solutions.empty()) return ikFailure(T_base_flange);
  v.joints = nearestSolution(solutions, from);
  return v;
}

TargetVerdict checkJointPath(const SafetyConfig& safety, const JointVector& from, const JointVector& to,
                             double& at_fraction) {
  double largest = 0;
  for (std::size_t i = 0; i < 6; ++i) largest = std::max(largest, std::fabs(to[i] - from[i]));
  const int steps = std::max(2, static_cast<int>(std::ceil(largest / kPathStepRad)));
  for (int k = 1; k < steps; ++k) {  // the end point is the target itself, checked already
    const double t = static_cast<double>(k) / steps;
    JointVector q{};
    for (std::size_t i = 0; i < 6; ++i) q[i] = from[i] + t * (to[i] - from[i]);
    TargetVerdict v = checkTargetSafety(safety, forwardKinematics(q));
    if (v.problem != ViewProblem::None) {
      at_fraction = t;
      return v;
    }
  }
  return {};
}

}  // namespace phenoarm::devices
