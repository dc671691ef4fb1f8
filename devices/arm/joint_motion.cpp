// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/joint_motion.h"

#include <algorithm>
#include <cmath>

namespace phenoarm::devices {

namespace {
constexpr double kAccelTimeAtFullSpeed_s = 0.1;  // ARTE: accelmax = velmax / 0.1 s
constexpr double kLinearSpeedMax_m_s = 5.5;      // ARTE linear_velmax
}  // namespace

JointMotion::JointMotion(std::vector<JointVector> path, int override_percent,
                         double linear_length_m)
    : path_(std::move(path)) {
  if (path_.empty()) path_.push_back(JointVector{});
  const double o = std::clamp(override_percent, 1, 100) / 100.0;
  const JointLimits& lim = rv3sdJointLimits();
  // Path length per joint (sum of |dq| over segments) and a joint-space arc length for
  // placing the samples along the normalised profile.
  JointVector length{};
  cumulative_.assign(path_.size(), 0.0);
  for (std::size_t k = 1; k < path_.size(); ++k) {
    double seg = 0;
    for (std::size_t i = 0; i < 6; ++i) {
      const double d = std::fabs(path_[k][i] - path_[k - 1][i]);
      length[i] += d;
      seg = std::max(seg, d / lim.max_speed_rad_s[i]);  // time-weighted: slowest joint rules
    }
    cumulative_[k] = cumulative_[k - 1] + seg;
  }
  const double total = cumulative_.back();
  for (double& c : cumulative_) c = total > 0 ? c / total : 1.0;

  // Trapezoid per joint: v = vmax * o, a = vmax / 0.1 s, so the ramp lasts 0.1 s * o.
  const double ramp = kAccelTimeAtFullSpeed_s * o;
  double T = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double v = lim.max_speed_rad_s[i] * o;
    const double a = lim.max_speed_rad_s[i] / kAccelTimeAtFullSpeed_s;
    const double d = length[i];
    const double Ti = d >= v * v / a ? d / v + v / a : 2 * std::sqrt(d / a);
    T = std::max(T, Ti);
  }
  if (linear_length_m > 0) {
    const double v = kLinearSpeedMax_m_s * o;
    T = std::max(T, linear_length_m / v + ramp);
  }
  duration_s_ = T;
  accel_time_s_ = std::min(ramp, T / 2);
}

double JointMotion::fraction(double t) const {
  const double T = duration_s_, ta = accel_time_s_;
  if (T <= 0 || t >= T) return 1.0;
  if (t <= 0) return 0.0;
  const double vp = 1.0 / (T - ta);  // peak of the normalised speed
  if (t < ta) return 0.5 * vp / ta * t * t;
  if (t <= T - ta) return vp * (t - ta / 2);
  return 1.0 - 0.5 * vp / ta * (T - t) * (T - t);
}

JointVector JointMotion::at(double t) const {
  const double s = fraction(t);
  if (path_.size() == 1 || s >= 1.0) return path_.back();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t k = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin(), 1),
                                              path_.size() - 1);
  const double span = cumulative_[k] - cumulative_[k - 1];
  const double u = span > 0 ? (s - cumulative_[k - 1]) / span : 1.0;
  JointVector q{};
  for (std::size_t i = 0; i < 6; ++i) q[i] = path_[k - 1][i] + u * (path_[k][i] - path_[k - 1][i]);
  return q;
}

}  // namespace phenoarm::devices
