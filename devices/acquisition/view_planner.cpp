// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/view_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/units.h"

namespace phenoarm::devices {

namespace {

std::string viewName(const PlannedView& v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "View %d (azimuth %.0f deg)", v.index, v.azimuth_deg);
  return buf;
}

}  // namespace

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

    TargetVerdict verdict = checkFlangeTarget(station.safety, v.T_base_flange, previous);
    if (verdict.joints) {
      const JointVector q = *verdict.joints;
      v.joints = q;
      v.configuration = configurationOf(q);
      double at = 0;
      verdict = checkJointPath(station.safety, previous, q, at);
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
