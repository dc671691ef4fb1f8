// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/gripper_probe.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/units.h"
#include "devices/acquisition/dslr_leaf_pose.h"
#include "devices/sim/session_simulator.h"

namespace phenoarm::devices {

namespace {

constexpr double kStemMarginM = 0.010;      ///< added to the measured stem radius
constexpr double kAboveTopMarginM = 0.020;  ///< above the plant's highest point
/// Planned joints keep this far from their limits: the controller re-solves the target from
/// its literal (rounded to 0.01 mm, 0.01 deg), and a joint planned exactly at its limit can
/// land just beyond it (error 2602, seen at J5 = 120.000 deg in bench-probing).
constexpr double kJointMarginRad = 0.1 * core::kRadPerDeg;

/// Empty when every joint is at least kJointMarginRad inside its limits, else which is not.
std::string jointMarginProblem(const JointVector& q) {
  const JointLimits& lim = rv3sdJointLimits();
  for (std::size_t i = 0; i < 6; ++i) {
    if (q[i] < lim.min_rad[i] + kJointMarginRad || q[i] > lim.max_rad[i] - kJointMarginRad) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "J%zu = %.2f deg is within 0.1 deg of its limits %.2f .. %.2f deg", i + 1,
                    q[i] * core::kDegPerRad, lim.min_rad[i] * core::kDegPerRad,
                    lim.max_rad[i] * core::kDegPerRad);
      return buf;
    }
  }
  return {};
}

/// 0, +step, -step, +2 step, ... up to 180 degrees once (as the DSLR targeting tries them).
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

/// An approach direction, its tilt from the normal and the tilt's azimuth (degrees).
struct Approach {
  Eigen::Vector3d dir;
  double tilt_deg, azimuth_deg;
  bool underside;
};

/// The normal first, then each tilt step up to max_tilt_deg in `azimuths` directions about
/// the normal, starting towards the arm (the base's z axis), whose reach is the usual limit.
std::vector<Approach> approachesFrom(const LeafTargetFrame& leaf, const Eigen::Vector3d& n,
                                     bool underside, const GripperProbeOptions& o) {
  std::vector<Approach> out{{n, 0, 0, underside}};
  if (!(o.max_tilt_deg > 0) || !(o.tilt_step_deg > 0) || o.tilt_azimuths < 1) return out;
  Eigen::Vector3d u = -leaf.center();
  u.z() = 0;
  u -= u.dot(n) * n;
  if (u.norm() < 1e-9) u = leaf.T_base_leaf.linear().col(0);
  u.normalize();
  const Eigen::Vector3d v = n.cross(u);
  for (double t = o.tilt_step_deg; t <= o.max_tilt_deg + 1e-9; t += o.tilt_step_deg) {
    for (int k = 0; k < o.tilt_azimuths; ++k) {
      // 0, +step, -step, +2 step, ...: nearest the arm's direction first.
      const int j = (k + 1) / 2 * (k % 2 ? 1 : -1);
      const double phi = j * 360.0 / o.tilt_azimuths;
      const double tr = t * core::kRadPerDeg, pr = phi * core::kRadPerDeg;
      const Eigen::Vector3d dir =
          std::cos(tr) * n + std::sin(tr) * (std::cos(pr) * u + std::sin(pr) * v);
      out.push_back({dir.normalized(), t, phi, underside});
    }
  }
  return out;
}

/// The upper side's approaches, then the underside's.
std::vector<Approach> approaches(const LeafTargetFrame& leaf, const GripperProbeOptions& o) {
  std::vector<Approach> out = approachesFrom(leaf, leaf.normal(), false, o);
  if (o.allow_underside) {
    const std::vector<Approach> under = approachesFrom(leaf, -leaf.normal(), true, o);
    out.insert(out.end(), under.begin(), under.end());
  }
  return out;
}

/// The joint nearest `ref` among q and q +- 2 pi on J4 and J6: keeps a straight-line path on
/// one continuous joint branch, as the controller simulator's MVS does.
JointVector nearestTurn(JointVector q, const JointVector& ref) {
  for (std::size_t i : {std::size_t{3}, std::size_t{5}}) {
    while (q[i] - ref[i] > core::kPi) q[i] -= 2 * core::kPi;
    while (q[i] - ref[i] < -core::kPi) q[i] += 2 * core::kPi;
  }
  return q;
}

/// The straight line from a (where the arm stands with joints q0) to b, orientation fixed:
/// safety and IK on q0's structure flags at every sample; passes with the joints at b.
TargetVerdict checkStraightLine(const SafetyConfig& safety, const core::Pose& a,
                                const core::Pose& b, const JointVector& q0, double step_m,
                                const std::string& what) {
  const Eigen::Vector3d d = b.translation() - a.translation();
  const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / std::max(step_m, 1e-4))));
  ArmConfiguration cfg = configurationOf(q0);
  cfg.turns = {};
  JointVector prev = q0;
  for (int k = 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    core::Pose T = a;
    T.translation() = a.translation() + u * d;
    char where[96];
    std::snprintf(where, sizeof where, "%s %.0f mm from its start: ", what.c_str(),
                  u * d.norm() * 1e3);
    TargetVerdict v = checkTargetSafety(safety, T);
    if (v.problem != ViewProblem::None) return {v.problem, where + v.message, {}};
    const IkSolution s = solveIk(T, cfg);
    if (!s.ok() && s.failure != IkFailure::JointLimit)
      return {ViewProblem::OutOfReach, where + s.message, {}};
    const JointVector q = nearestTurn(s.q, prev);
    if (auto lim = checkJointLimits(q); !lim)
      return {ViewProblem::JointLimit, where + lim.error().message, {}};
    if (const std::string m = jointMarginProblem(q); !m.empty())
      return {ViewProblem::JointLimit, where + m, {}};
    prev = q;
  }
  return {ViewProblem::None, {}, prev};
}

/// One roll: every check of planGripperProbe; the verdict's joints are unused.
TargetVerdict checkRoll(const SafetyConfig& safety, GripperProbePlan& p, const JointVector& start,
                        double step_m) {
  TargetVerdict v = checkFlangeTarget(safety, p.T_base_flange_approach, start);
  if (!v.joints) return {v.problem, "at the approach pose: " + v.message, {}};
  const JointVector qa = *v.joints;
  if (const std::string m = jointMarginProblem(qa); !m.empty())
    return {ViewProblem::JointLimit, "at the approach pose: " + m, {}};
  double at = 0;
  v = checkJointPath(safety, start, qa, at);
  if (v.problem != ViewProblem::None)
    return {v.problem, "on the joint path to the approach pose: " + v.message, {}};
  v = checkStraightLine(safety, p.T_base_flange_approach, p.T_base_flange_touch, qa, step_m,
                        "on the straight approach");
  if (!v.joints) return v;
  const JointVector qt = *v.joints;
  v = checkStraightLine(safety, p.T_base_flange_touch, p.T_base_flange_retreat, qt, step_m,
                        "on the straight retreat");
  if (!v.joints) return v;
  p.approach_joints = qa;
  p.touch_joints = qt;
  p.retreat_joints = *v.joints;
  return {};
}

}  // namespace

core::Pose simulatedFlangeGripper() {
  return sim::simulatedCalibration(sim::TofCameraParams{}).T_flange_gripper;
}

KeepOutCylinder probeKeepOut(const StationConfig& station, const core::PlantTraits& traits) {
  KeepOutCylinder k = station.safety.plant;
  k.radius_m = traits.stem_diameter_m ? *traits.stem_diameter_m / 2 + kStemMarginM
                                      : kProbeDefaultStemKeepOutRadiusM;
  if (traits.plant_height_m)
    k.z_max_m = traits.soil_height_m + *traits.plant_height_m + kAboveTopMarginM;
  return k;
}

SafetyConfig probeSafetyConfig(const StationConfig& station, const GripperProbeOptions& options) {
  SafetyConfig s = station.safety;
  s.T_flange_camera = options.T_flange_gripper;
  s.camera_clearance_m = options.gripper_clearance_m;
  if (options.keep_out) {
    s.plant = *options.keep_out;
  } else {
    s.plant.radius_m = kProbeDefaultStemKeepOutRadiusM;
  }
  const double floor = options.min_body_z_m.value_or(station.plant_base_base.z());
  s.flange_box.min_m.z() = std::min(s.flange_box.min_m.z(), floor);
  s.camera_box.min_m.z() = std::min(s.camera_box.min_m.z(), floor);
  return s;
}

core::Pose gripperPoseAtLeaf(const LeafTargetFrame& leaf, double offset_m, double roll_rad) {
  // The same frame as the DSLR's at a stand-off: tool z against the normal, x across the midrib.
  return dslrPoseAtLeaf(leaf, offset_m, roll_rad);
}

core::Pose gripperPoseAlong(const LeafTargetFrame& leaf, const Eigen::Vector3d& approach_dir,
                            double offset_m, double roll_rad) {
  const Eigen::Vector3d a = approach_dir.normalized();
  const Eigen::Vector3d x0 = leaf.T_base_leaf.linear().col(0);
  Eigen::Vector3d x = x0 - x0.dot(a) * a;
  if (x.norm() < 1e-9) x = leaf.T_base_leaf.linear().col(1);  // tilted onto the leaf's x
  x = Eigen::AngleAxisd(roll_rad, a) * x.normalized();
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = (-a).cross(x);
  T.linear().col(2) = -a;
  T.translation() = leaf.center() + offset_m * a;
  return T;
}

core::Pose flangeForGripper(const core::Pose& T_base_gripper, const core::Pose& T_flange_gripper) {
  return T_base_gripper * T_flange_gripper.inverse();
}

GripperProbePlan planGripperProbe(const StationConfig& station, const LeafTargetFrame& leaf,
                                  int leaf_index, const JointVector& start_joints,
                                  const GripperProbeOptions& options) {
  const SafetyConfig safety = probeSafetyConfig(station, options);
  GripperProbePlan nominal;
  int tried = 0;
  for (const Approach& ap : approaches(leaf, options)) {
    for (double roll : rollsDeg(options.roll_step_deg)) {
      const double r = roll * core::kRadPerDeg;
      GripperProbePlan p;
      p.leaf_index = leaf_index;
      p.roll_deg = roll;
      p.tilt_deg = ap.tilt_deg;
      p.tilt_azimuth_deg = ap.azimuth_deg;
      p.approach_dir = ap.dir;
      p.underside = ap.underside;
      p.T_base_gripper = gripperPoseAlong(leaf, ap.dir, 0, r);
      p.T_base_flange_touch = flangeForGripper(p.T_base_gripper, options.T_flange_gripper);
      p.T_base_flange_approach = flangeForGripper(
          gripperPoseAlong(leaf, ap.dir, options.approach_m, r), options.T_flange_gripper);
      p.T_base_flange_retreat = flangeForGripper(
          gripperPoseAlong(leaf, ap.dir, options.retreat_m, r), options.T_flange_gripper);
      const TargetVerdict v = checkRoll(safety, p, start_joints, options.line_step_m);
      ++tried;
      p.problem = v.problem;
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
  const Eigen::Vector3d c = leaf.center() * 1e3;
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "Leaf %d cannot be probed: no gripper pose reaches its centre at (%.0f, %.0f, %.0f) mm "
      "(%d poses tried: rotations every %.0f deg, approach tilted up to %.0f deg from "
      "the normal%s; approach %.0f mm, retreat %.0f mm); the nominal one (along the normal, "
      "0 deg) is refused (%s) ",
      leaf_index, c.x(), c.y(), c.z(), tried, options.roll_step_deg,
      std::max(0.0, options.max_tilt_deg), options.allow_underside ? ", both sides" : "",
      options.approach_m * 1e3, options.retreat_m * 1e3, viewProblemName(nominal.problem));
  // checkSafeTarget calls the second body "the camera"; here it is the gripper.
  std::string why = nominal.reason;
  for (std::size_t at = why.find("the camera"); at != std::string::npos;
       at = why.find("the camera", at))
    why.replace(at, 10, "the gripper");
  nominal.reason = buf + why;
  nominal.poses_tried = tried;
  return nominal;
}

}  // namespace phenoarm::devices
