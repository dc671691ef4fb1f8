// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/calibration_moves.h"

#include <cmath>

namespace phenoarm::calib {

namespace {

// Seconds the slowest joint needs at full speed: the same weighting the driver uses to pick
// the configuration nearest the current joints.
double jointTime(const devices::JointVector& a, const devices::JointVector& b) {
  const devices::JointLimits& lim = devices::rv3sdJointLimits();
  double t = 0;
  for (std::size_t i = 0; i < 6; ++i) t += std::fabs(a[i] - b[i]) / lim.max_speed_rad_s[i];
  return t;
}

// Empty when `move` can be taken from `from` (its joints are then set), else why not.
std::string check(CalibrationMove& move, const devices::SafetyConfig& station,
                  const devices::SafetyConfig& dslr, const devices::JointVector& from) {
  devices::TargetVerdict v = devices::checkFlangeTarget(station, move.T_base_flange, from);
  if (v.problem != devices::ViewProblem::None) return v.message;
  if (devices::TargetVerdict d = devices::checkTargetSafety(dslr, move.T_base_flange);
      d.problem != devices::ViewProblem::None)
    return "DSLR: " + d.message;
  for (const devices::SafetyConfig* body : {&station, &dslr}) {
    double at = 0;
    devices::TargetVerdict p = devices::checkJointPath(*body, from, *v.joints, at);
    if (p.problem != devices::ViewProblem::None)
      return "on the way there (" + std::to_string(static_cast<int>(at * 100)) +
             " %): " + p.message;
  }
  move.joints = v.joints;
  return {};
}

}  // namespace

CalibrationMoves planCalibrationMoves(const std::vector<core::Pose>& T_base_dslr,
                                      const core::Pose& T_flange_dslr_nominal,
                                      const devices::SafetyConfig& safety,
                                      const devices::JointVector& start) {
  devices::SafetyConfig dslr = safety;
  dslr.T_flange_camera = T_flange_dslr_nominal;
  std::vector<CalibrationMove> remaining;
  for (std::size_t i = 0; i < T_base_dslr.size(); ++i)
    remaining.push_back(
        {static_cast<int>(i), T_base_dslr[i] * T_flange_dslr_nominal.inverse(), std::nullopt, {}});
  CalibrationMoves out;
  devices::JointVector from = start;
  while (!remaining.empty()) {
    std::size_t best = remaining.size();
    double best_time = 0;
    for (std::size_t i = 0; i < remaining.size(); ++i) {
      remaining[i].joints.reset();
      remaining[i].reason = check(remaining[i], safety, dslr, from);
      if (!remaining[i].reason.empty()) continue;
      const double t = jointTime(from, *remaining[i].joints);
      if (best == remaining.size() || t < best_time) {
        best = i;
        best_time = t;
      }
    }
    if (best == remaining.size()) break;
    from = *remaining[best].joints;
    out.order.push_back(remaining[best]);
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(best));
  }
  out.skipped = std::move(remaining);
  return out;
}

}  // namespace phenoarm::calib
