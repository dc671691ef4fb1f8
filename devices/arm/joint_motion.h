// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "devices/arm/rv3sd_kinematics.h"

/// Timing of a simulated arm move: a joint path traversed with a trapezoidal speed profile.
namespace phenoarm::devices {

/// A move along a piecewise-linear joint path (two samples for MOV, many for a straight-line
/// MVS), timed from the joint speed limits and the override. Times are simulated seconds.
class JointMotion {
 public:
  /// Plans the path. Each joint may move at max_speed * override / 100 and accelerates at
  /// max_speed / 0.1 s (ARTE's accelmax assumption, rv3sd-kinematics.md §3); the move takes
  /// as long as its slowest joint, and at least linear_length_m / (5.5 m/s * override / 100)
  /// (ARTE's linear_velmax). All joints follow one normalised profile so they arrive together.
  JointMotion(std::vector<JointVector> path, int override_percent, double linear_length_m = 0);

  double duration() const { return duration_s_; }
  /// Joint angles at `t` seconds after the start (clamped to [0, duration]).
  JointVector at(double t) const;
  const JointVector& target() const { return path_.back(); }

 private:
  double fraction(double t) const;  // 0..1 of the path length at time t

  std::vector<JointVector> path_;
  std::vector<double> cumulative_;  // normalised arc length at each sample
  double duration_s_ = 0;
  double accel_time_s_ = 0;
};

}  // namespace phenoarm::devices
