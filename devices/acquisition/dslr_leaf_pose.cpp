// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/dslr_leaf_pose.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/units.h"

namespace phenoarm::devices {

namespace {

/// 0, +step, -step, +2 step, ... up to 180 degrees once.
std::vector<double> rollsDeg(double step) {
  std::vector<double> r{0};
  if (!(step > 0)) return r;
  for (double a = step; a < 180 - 1e-9; a += step) {
    r.push_back(a);
    r.push_back(-a);
  }
  if (std::fabs(std::fmod(180.0, step)) < 1e-9) r.push_back(180);
  return r;
}

/// The nominal stand-off, then the focus range's steps nearest to it first.
std::vector<double> standoffs(const DslrPoseOptions& o) {
  std::vector<double> d{o.standoff_m};
  if (!(o.standoff_step_m > 0)) return d;
  for (int k = 1;; ++k) {
    const double up = o.standoff_m + k * o.standoff_step_m;
    const double down = o.standoff_m - k * o.standoff_step_m;
    const bool up_ok = up <= o.max_standoff_m + 1e-9, down_ok = down >= o.min_standoff_m - 1e-9;
    if (!up_ok && !down_ok) break;
    if (down_ok) d.push_back(down);
    if (up_ok) d.push_back(up);
  }
  return d;
}

}  // namespace

core::Pose dslrPoseAtLeaf(const LeafTargetFrame& leaf, double standoff_m, double roll_rad) {
  const Eigen::Matrix3d R_leaf = leaf.T_base_leaf.linear();
  const Eigen::Vector3d n = R_leaf.col(2);
  const Eigen::Vector3d x = Eigen::AngleAxisd(roll_rad, n) * Eigen::Vector3d(R_leaf.col(0));
  const Eigen::Vector3d z = -n;
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = leaf.center() + standoff_m * n;
  return T;
}

std::optional<core::Pose> dslrPoseAtLeafTilted(const LeafTargetFrame& leaf, double standoff_m,
                                               double roll_rad, double tilt_rad,
                                               const Eigen::Vector3d& towards_base) {
  if (tilt_rad == 0) return dslrPoseAtLeaf(leaf, standoff_m, roll_rad);
  const Eigen::Vector3d n = leaf.normal();
  Eigen::Vector3d t = towards_base - leaf.center();
  t -= t.dot(n) * n;
  if (t.norm() < 1e-9) return std::nullopt;
  t.normalize();
  const Eigen::Vector3d v = std::cos(tilt_rad) * n + std::sin(tilt_rad) * t;  // centre to camera
  Eigen::Vector3d x0 = leaf.T_base_leaf.linear().col(0);
  x0 -= x0.dot(v) * v;
  if (x0.norm() < 1e-9) x0 = v.unitOrthogonal();
  const Eigen::Vector3d x = Eigen::AngleAxisd(roll_rad, v) * x0.normalized();
  const Eigen::Vector3d z = -v;
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = leaf.center() + standoff_m * v;
  return T;
}

namespace {

/// 0, then every tilt step up to the largest tilt.
std::vector<double> tiltsDeg(const DslrPoseOptions& o) {
  std::vector<double> t{0};
  if (!(o.tilt_step_deg > 0)) return t;
  for (double a = o.tilt_step_deg; a <= o.max_tilt_deg + 1e-9; a += o.tilt_step_deg) t.push_back(a);
  return t;
}

}  // namespace

DslrLeafPose planDslrLeafPose(const StationConfig& station, const LeafTargetFrame& leaf,
                              const JointVector& start_joints, const DslrPoseOptions& options) {
  SafetyConfig safety = station.safety;
  safety.T_flange_camera = options.T_flange_dslr;
  safety.camera_clearance_m = options.camera_clearance_m;
  if (options.keep_out) safety.plant = *options.keep_out;
  const core::Pose T_dslr_flange = options.T_flange_dslr.inverse();

  DslrLeafPose nominal;
  int tried = 0;
  for (double tilt : tiltsDeg(options)) {
    for (double d : standoffs(options)) {
      for (double roll : rollsDeg(options.roll_step_deg)) {
        DslrLeafPose p;
        p.standoff_m = d;
        p.roll_deg = roll;
        p.tilt_deg = tilt;
        const auto T_base_dslr = dslrPoseAtLeafTilted(
            leaf, d, roll * core::kRadPerDeg, tilt * core::kRadPerDeg, options.tilt_towards_base);
        if (!T_base_dslr) continue;
        p.T_base_dslr = *T_base_dslr;
        p.T_base_flange = p.T_base_dslr * T_dslr_flange;
        TargetVerdict v = checkFlangeTarget(safety, p.T_base_flange, start_joints);
        double at = 0;
        if (v.joints) {
          const JointVector q = *v.joints;
          v = checkJointPath(safety, start_joints, q, at);
          if (v.problem == ViewProblem::None) v.joints = q;
          else v.message = "on the joint path to it: " + v.message;
        }
        ++tried;
        p.problem = v.problem;
        p.joints = v.joints;
        if (p.reachable()) {
          p.poses_tried = tried;
          return p;
        }
        if (tried == 1) {
          nominal = p;
          nominal.reason = v.message;
        }
      }
    }
  }
  const Eigen::Vector3d c = leaf.center() * 1e3;
  char tilts[80] = "";
  if (options.max_tilt_deg > 0 && options.tilt_step_deg > 0)
    std::snprintf(tilts, sizeof tilts, ", axis tilted from the normal up to %.0f deg",
                  options.max_tilt_deg);
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "No DSLR pose reaches the leaf centre at (%.0f, %.0f, %.0f) mm: %d poses tried "
                "(stand-off %.0f..%.0f mm, rotations about the normal every %.0f deg%s); the "
                "nominal one (%.0f mm, 0 deg) is refused: %s - ",
                c.x(), c.y(), c.z(), tried, options.min_standoff_m * 1e3,
                options.max_standoff_m * 1e3, options.roll_step_deg, tilts,
                options.standoff_m * 1e3, viewProblemName(nominal.problem));
  nominal.reason = buf + nominal.reason;
  nominal.poses_tried = tried;
  return nominal;
}

}  // namespace phenoarm::devices
