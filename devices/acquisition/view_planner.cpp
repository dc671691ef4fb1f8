// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/view_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/units.h"

namespace phenoarm::devices {

namespace {

/// Path samples at most this far apart in any joint: 2 degrees moves the camera at most
/// about 30 mm at the arm's full reach, well inside the 60 mm camera clearance.
constexpr double kPathStepRad = 2.0 * core::kRadPerDeg;

/// A check of one target against the safety config: the problem kind and the message.
struct SafetyVerdict {
  ViewProblem problem = ViewProblem::None;
  std::string message;
};

SafetyVerdict checkSafety(const SafetyConfig& safety, const core::Pose& T_base_flange) {
  // The keep-out alone (boxes opened wide) tells the two kinds of refusal apart without
  // reading the message.
  SafetyConfig keep_out_only = safety;
  for (SafetyBox* b : {&keep_out_only.flange_box, &keep_out_only.camera_box}) {
    b->min_m = Eigen::Vector3d::Constant(-1e3);
    b->max_m = Eigen::Vector3d::Constant(1e3);
  }
  if (auto s = checkSafeTarget(keep_out_only, T_base_flange); !s)
    return {ViewProblem::KeepOut, s.error().message};
  if (auto s = checkSafeTarget(safety, T_base_flange); !s)
    return {ViewProblem::SafetyBox, s.error().message};
  return {};
}

/// Why no IK solution within the limits exists: a joint limit when some branch reaches the
/// wrist centre, else out of reach.
SafetyVerdict ikFailure(const core::Pose& T_base_flange) {
  std::string first_message;
  for (int fl1 = 7; fl1 >= 0; --fl1) {
    const IkSolution s = solveIk(T_base_flange, ArmConfiguration::fromFlags(fl1, 0));
    if (s.failure == IkFailure::JointLimit) return {ViewProblem::JointLimit, s.message};
    if (first_message.empty()) first_message = s.message;
  }
  return {ViewProblem::OutOfReach, first_message};
}

/// The solution nearest `from`, each joint's change weighted by its travel time.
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

/// The first unsafe point of the joint-linear path (from, to], or None.
SafetyVerdict checkPath(const SafetyConfig& safety, const JointVector& from, const JointVector& to,
                        double& at_fraction) {
  double largest = 0;
  for (std::size_t i = 0; i < 6; ++i) largest = std::max(largest, std::fabs(to[i] - from[i]));
  const int steps = std::max(2, static_cast<int>(std::ceil(largest / kPathStepRad)));
  for (int k = 1; k < steps; ++k) {  // the end point is the view itself, checked already
    const double t = static_cast<double>(k) / steps;
    JointVector q{};
    for (std::size_t i = 0; i < 6; ++i) q[i] = from[i] + t * (to[i] - from[i]);
    SafetyVerdict v = checkSafety(safety, forwardKinematics(q));
    if (v.problem != ViewProblem::None) {
      at_fraction = t;
      return v;
    }
  }
  return {};
}

std::string viewName(const PlannedView& v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "View %d (azimuth %.0f deg)", v.index, v.azimuth_deg);
  return buf;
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

bool ViewPlan::allReachable() const {
  return std::all_of(views.begin(), views.end(),
                     [](const PlannedView& v) { return v.reachable(); });
}

std::string ViewPlan::problems() const {
  std::string out;
  for (const PlannedView& v : views)
    if (!v.reachable()) out += v.reason + "\n";
  return out;
}

std::vector<double> spreadAzimuths(int count, double span_deg) {
  std::vector<double> az;
  if (count <= 0) return az;
  if (count == 1) return {0.0};
  for (int i = 0; i < count; ++i) az.push_back(-span_deg / 2 + span_deg * i / (count - 1));
  return az;
}

ViewPlan planViews(const StationConfig& station, const sim::ViewArc& arc,
                   const JointVector& start_joints) {
  ViewPlan plan;
  const Eigen::Vector3d target =
      station.plant_base_base + Eigen::Vector3d(0, 0, arc.look_at_height_m);
  const std::vector<core::Pose> cameras = sim::planViewArc(target, arc);
  const core::Pose T_tof_flange = station.calibration.T_flange_tof.inverse();
  JointVector previous = start_joints;
  int previous_view = -1;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    PlannedView v;
    v.index = static_cast<int>(i);
    v.azimuth_deg = arc.azimuths_deg[i];
    v.T_base_tof = cameras[i];
    v.T_base_flange = cameras[i] * T_tof_flange;
    const std::string name = viewName(v);

    SafetyVerdict verdict = checkSafety(station.safety, v.T_base_flange);
    if (verdict.problem == ViewProblem::None) {
      const std::vector<JointVector> solutions = allIkSolutions(v.T_base_flange);
      if (solutions.empty()) {
        verdict = ikFailure(v.T_base_flange);
      } else {
        const JointVector q = nearestSolution(solutions, previous);
        v.joints = q;
        v.configuration = configurationOf(q);
        double at = 0;
        verdict = checkPath(station.safety, previous, q, at);
        if (verdict.problem != ViewProblem::None) {
          v.on_path = true;
          char where[160];
          std::snprintf(where, sizeof where, "on the joint path from %s, %.0f %% of the way: ",
                        previous_view < 0 ? "the start pose"
                                          : ("view " + std::to_string(previous_view)).c_str(),
                        at * 100);
          verdict.message = where + verdict.message;
        }
      }
    }
    v.problem = verdict.problem;
    if (!v.reachable()) {
      v.reason = name + ": " + viewProblemName(v.problem) + " - " + verdict.message;
    } else {
      previous = *v.joints;
      previous_view = v.index;
    }
    plan.views.push_back(std::move(v));
  }
  return plan;
}

ViewPlan planViewsNearestFirst(const StationConfig& station, const sim::ViewArc& arc,
                               const JointVector& start_joints) {
  ViewPlan forward = planViews(station, arc, start_joints);
  if (forward.allReachable()) return forward;
  sim::ViewArc reversed = arc;
  std::reverse(reversed.azimuths_deg.begin(), reversed.azimuths_deg.end());
  ViewPlan backward = planViews(station, reversed, start_joints);
  return backward.allReachable() ? backward : forward;
}

}  // namespace phenoarm::devices
