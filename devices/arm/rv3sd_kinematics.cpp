// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/rv3sd_kinematics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/units.h"

namespace phenoarm::devices {

namespace {

using core::kPi;
using core::kRadPerDeg;

// Standard DH of rv3sd-kinematics.md §1 [ARTE], metres; theta_2 carries the -90 deg offset.
constexpr double kD[6] = {0.350, 0, 0, 0.270, 0, 0.085};
constexpr double kA[6] = {0.095, 0.245, 0.135, 0, 0, 0};
constexpr double kAlpha[6] = {-kPi / 2, 0, -kPi / 2, kPi / 2, -kPi / 2, 0};
constexpr double kThetaOffset[6] = {0, -kPi / 2, 0, 0, 0, 0};

// Elbow-to-wrist-centre distance L4 = sqrt(a3^2 + d4^2) and the fixed angle phi between a3
// and L4 (§5), from the DH numbers.
const double kL2 = kA[1];
const double kL4 = std::hypot(kA[2], kD[3]);
const double kPhi = std::acos((kA[2] * kA[2] + kL4 * kL4 - kD[3] * kD[3]) / (2 * kA[2] * kL4));

// A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha).
core::Pose dhLink(int i, double q) {
  const double th = q + kThetaOffset[i];
  core::Pose T = core::Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(kAlpha[i], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(kA[i] * std::cos(th), kA[i] * std::sin(th), kD[i]);
  return T;
}

double wrapPi(double a) {
  a = std::remainder(a, 2 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2 * kPi : a;
}

Eigen::Vector3d wristCentre(const core::Pose& T) {
  return T.translation() - kD[5] * T.linear().col(2);
}

bool posesMatch(const core::Pose& a, const core::Pose& b) {
  return (a.translation() - b.translation()).norm() < 1e-9 &&
         (a.linear() - b.linear()).norm() < 1e-9;
}

// One wrapped branch of §5, or false when its acos leaves [-1, 1].
bool solveBranch(const core::Pose& T, bool right, bool above, bool non_flip, JointVector& q) {
  const Eigen::Vector3d W = wristCentre(T);
  q[0] = wrapPi(std::atan2(W.y(), W.x()) + (right ? 0.0 : kPi));
  const Eigen::Vector3d p1 = dhLink(0, q[0]).inverse() * W;
  const double r = std::hypot(p1.x(), p1.y());
  const double beta = std::atan2(-p1.y(), p1.x());
  const double cg = (kL2 * kL2 + r * r - kL4 * kL4) / (2 * r * kL2);
  const double ce = (kL2 * kL2 + kL4 * kL4 - r * r) / (2 * kL2 * kL4);
  constexpr double kSlack = 1e-12;  // rounding at full stretch
  if (!(r > 0) || std::fabs(cg) > 1 + kSlack || std::fabs(ce) > 1 + kSlack) return false;
  const double gamma = std::acos(std::clamp(cg, -1.0, 1.0));
  const double eta = std::acos(std::clamp(ce, -1.0, 1.0));
  q[1] = wrapPi(above ? kPi / 2 - beta - gamma : kPi / 2 - beta + gamma);
  q[2] = wrapPi(above ? kPi - kPhi - eta : kPi - kPhi + eta);

  const core::Pose T03 = dhLink(0, q[0]) * dhLink(1, q[1]) * dhLink(2, q[2]);
  const Eigen::Matrix3d R36 = T03.linear().transpose() * T.linear();
  const double c5 = std::clamp(R36(2, 2), -1.0, 1.0);
  const double w = non_flip ? 1.0 : -1.0;
  const double s5 = w * std::sqrt(std::max(0.0, 1 - c5 * c5));
  if (std::fabs(s5) < 1e-10) {
    // Wrist singularity: only q4 + q6 is defined; q4 = 0 as in ARTE.
    q[3] = 0;
    q[4] = std::atan2(0.0, c5);
    q[5] = std::atan2(R36(1, 0), R36(0, 0));
  } else {
    q[4] = std::atan2(s5, c5);
    q[3] = std::atan2(-w * R36(1, 2), -w * R36(0, 2));
    q[5] = std::atan2(-w * R36(2, 1), w * R36(2, 0));
  }
  return true;
}

std::string deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", rad / kRadPerDeg);
  return buf;
}

}  // namespace

const JointLimits& rv3sdJointLimits() {
  static const JointLimits kLimits = [] {
    JointLimits l;
    const double mn[6] = {-170, -90, -20, -160, -120, -360};
    const double mx[6] = {170, 135, 171, 160, 120, 360};
    const double sp[6] = {250, 187, 250, 412, 412, 660};
    for (std::size_t i = 0; i < 6; ++i) {
      l.min_rad[i] = mn[i] * kRadPerDeg;
      l.max_rad[i] = mx[i] * kRadPerDeg;
      l.max_speed_rad_s[i] = sp[i] * kRadPerDeg;
    }
    return l;
  }();
  return kLimits;
}

int ArmConfiguration::fl2() const {
  unsigned v = 0;
  for (std::size_t i = 0; i < 6; ++i) v |= (static_cast<unsigned>(turns[i]) & 0xFu) << (4 * i);
  return static_cast<int>(v);
}

ArmConfiguration ArmConfiguration::fromFlags(int fl1, int fl2) {
  ArmConfiguration c;
  c.right = (fl1 & 4) != 0;
  c.above = (fl1 & 2) != 0;
  c.non_flip = (fl1 & 1) != 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const int nib = (static_cast<unsigned>(fl2) >> (4 * i)) & 0xF;
    c.turns[i] = nib >= 8 ? nib - 16 : nib;  // signed 4 bits
  }
  return c;
}

core::Pose forwardKinematics(const JointVector& q) {
  core::Pose T = core::Pose::Identity();
  for (int i = 0; i < 6; ++i) T = T * dhLink(i, q[static_cast<std::size_t>(i)]);
  return T;
}

ArmConfiguration configurationOf(const JointVector& q) {
  const core::Pose T = forwardKinematics(q);
  const Eigen::Vector3d W = wristCentre(T);
  ArmConfiguration c;
  c.right = W.x() * std::cos(q[0]) + W.y() * std::sin(q[0]) >= 0;
  const double q3 = wrapPi(q[2]);
  c.above = q3 >= -kPhi - 1e-12 && q3 < kPi - kPhi;
  c.non_flip = wrapPi(q[4]) >= 0;
  for (std::size_t i = 0; i < 6; ++i)
    c.turns[i] = static_cast<int>(std::lround((q[i] - wrapPi(q[i])) / (2 * kPi)));
  return c;
}

core::Status checkJointLimits(const JointVector& q) {
  const JointLimits& l = rv3sdJointLimits();
  for (std::size_t i = 0; i < 6; ++i) {
    constexpr double kTol = 1e-9;  // a pose solved exactly at a limit is still allowed
    if (!std::isfinite(q[i]) || q[i] < l.min_rad[i] - kTol || q[i] > l.max_rad[i] + kTol)
      return core::makeError(core::ErrorCode::InvalidInput,
                             "J" + std::to_string(i + 1) + " = " + deg(q[i]) +
                                 " deg is outside its limits " + deg(l.min_rad[i]) + " .. " +
                                 deg(l.max_rad[i]) + " deg; choose a pose the RV-3SD reaches.");
  }
  return core::Ok{};
}

IkSolution solveIk(const core::Pose& T, const ArmConfiguration& config) {
  IkSolution out;
  JointVector q{};
  const bool solved = solveBranch(T, config.right, config.above, config.non_flip, q);
  if (!solved || !posesMatch(forwardKinematics(q), T) || !configurationOf(q).sameBranch(config)) {
    bool any = false;
    for (int b = 0; b < 8 && !any; ++b) {
      JointVector other{};
      any = solveBranch(T, b & 4, b & 2, b & 1, other) && posesMatch(forwardKinematics(other), T);
    }
    const Eigen::Vector3d W = wristCentre(T) * 1e3;
    char where[96];
    std::snprintf(where, sizeof where, "wrist centre (%.1f, %.1f, %.1f) mm", W.x(), W.y(), W.z());
    out.failure = any ? IkFailure::NoSuchConfiguration : IkFailure::Unreachable;
    out.message = any ? std::string("The pose is reachable, but not with structure flags FL1=") +
                            std::to_string(config.fl1()) + " (" + where +
                            "); use another configuration."
                      : std::string("The pose is out of the RV-3SD's reach (") + where +
                            "); move the target closer to the shoulder.";
    return out;
  }
  for (std::size_t i = 0; i < 6; ++i) q[i] += 2 * kPi * config.turns[i];
  out.q = q;
  if (auto lim = checkJointLimits(q); !lim) {
    out.failure = IkFailure::JointLimit;
    out.message = lim.error().message;
  }
  return out;
}

core::Result<JointVector> inverseKinematics(const core::Pose& T, const ArmConfiguration& config) {
  IkSolution s = solveIk(T, config);
  if (!s.ok()) return core::makeError(core::ErrorCode::InvalidInput, s.message);
  return s.q;
}

std::vector<JointVector> allIkSolutions(const core::Pose& T) {
  std::vector<JointVector> out;
  for (int b = 0; b < 8; ++b) {
    JointVector q{};
    if (!solveBranch(T, b & 4, b & 2, b & 1, q) || !posesMatch(forwardKinematics(q), T)) continue;
    for (int turn = -1; turn <= 1; ++turn) {
      JointVector t = q;
      t[5] += 2 * kPi * turn;
      if (checkJointLimits(t)) out.push_back(t);
    }
  }
  return out;
}

}  // namespace phenoarm::devices
