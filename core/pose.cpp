// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/pose.h"

#include "core/units.h"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

namespace phenoarm::core {

namespace {

constexpr double kMPerMm = 1e-3;
constexpr const char* kFieldNames[6] = {"X", "Y", "Z", "A", "B", "C"};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) {
    s.remove_suffix(1);
  }
  return s;
}

// std::from_chars, not strtod: the GUI's locale may use a decimal comma.
bool parseDouble(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(out);
}

std::string formatFixed2(double v) {
  // Values that round to zero print as "0.00", not "-0.00".
  if (std::fabs(v) < 0.005) v = 0.0;
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  if (ec != std::errc()) return "nan";
  return std::string(buf, end);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

Pose poseFromController(const ControllerPose& p) {
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(p.c_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(p.b_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(p.a_deg * kRadPerDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x_mm, p.y_mm, p.z_mm) * kMPerMm;
  return T;
}

ControllerPose controllerFromPose(const Pose& T_base_flange) {
  const Eigen::Matrix3d R = T_base_flange.linear();
  // R = Rz(C) Ry(B) Rx(A) gives R(2,0) = -sin B, and cos B = |(R(0,0), R(1,0))| >= 0, so atan2
  // yields B in [-90, 90] deg.
  const double cos_b = std::hypot(R(0, 0), R(1, 0));
  const double b = std::atan2(-R(2, 0), cos_b);
  // Near B = +-90 (gimbal lock) C is ill-conditioned, and at exactly +-90 only A - C or A + C is
  // defined; C = 0 is chosen there. A is then taken from what remains, Rx(A) = (Rz(C) Ry(B))^T R,
  // so whatever C is, the three angles rebuild R to rounding error.
  const double c = cos_b > 1e-12 ? std::atan2(R(1, 0), R(0, 0)) : 0.0;
  const Eigen::Matrix3d Rx = (Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()))
                                 .toRotationMatrix()
                                 .transpose() *
                             R;
  const double a = std::atan2(Rx(2, 1), Rx(1, 1));
  ControllerPose p;
  p.x_mm = T_base_flange.translation().x() / kMPerMm;
  p.y_mm = T_base_flange.translation().y() / kMPerMm;
  p.z_mm = T_base_flange.translation().z() / kMPerMm;
  p.a_deg = a / kRadPerDeg;
  p.b_deg = b / kRadPerDeg;
  p.c_deg = c / kRadPerDeg;
  return p;
}

Result<ControllerPose> parseControllerPoseString(std::string_view text) {
  const auto fail = [&](const std::string& problem) {
    return makeError(ErrorCode::InvalidInput,
                     "controller pose \"" + std::string(text) + "\": " + problem +
                         " (expected X;x;Y;y;Z;z;A;a;B;b;C;c, mm and deg)");
  };
  std::vector<std::string_view> tokens;
  for (std::size_t start = 0;;) {
    const std::size_t semi = text.find(';', start);
    tokens.push_back(
        trim(text.substr(start, semi == std::string_view::npos ? semi : semi - start)));
    if (semi == std::string_view::npos) break;
    start = semi + 1;
  }
  // A trailing ';' is harmless.
  if (tokens.size() > 1 && tokens.back().empty()) tokens.pop_back();
  double values[6] = {};
  for (std::size_t i = 0; i < 6; ++i) {
    const std::string name = kFieldNames[i];
    if (tokens.size() <= 2 * i || (tokens.size() == 1 && tokens[0].empty()))
      return fail("field " + name + " missing");
    if (tokens[2 * i] != name) {
      return fail("field " + name + " expected, found \"" + std::string(tokens[2 * i]) + "\"");
    }
    if (tokens.size() <= 2 * i + 1) return fail("field " + name + " has no value");
    if (!parseDouble(tokens[2 * i + 1], values[i])) {
      return fail("field " + name + " value \"" + std::string(tokens[2 * i + 1]) +
                  "\" is not a finite number");
    }
  }
  if (tokens.size() > 12)
    return fail("unexpected extra field \"" + std::string(tokens[12]) + "\" after C");
  return ControllerPose{values[0], values[1], values[2], values[3], values[4], values[5]};
}

std::string formatControllerPoseString(const ControllerPose& p) {
  const double values[6] = {p.x_mm, p.y_mm, p.z_mm, p.a_deg, p.b_deg, p.c_deg};
  std::string out;
  for (int i = 0; i < 6; ++i) {
    if (i > 0) out += ';';
    out += kFieldNames[i];
    out += ';';
    out += formatFixed2(values[i]);
  }
  return out;
}

std::array<double, 16> poseToRowMajor(const Pose& T) {
  std::array<double, 16> m{};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(r * 4 + c)] = T.matrix()(r, c);
  }
  return m;
}

Result<Pose> poseFromRowMajor(const std::array<double, 16>& m, double tolerance) {
  const auto fail = [](const std::string& problem) {
    return makeError(ErrorCode::InvalidInput, "not a rigid transform (" + problem + ")");
  };
  for (std::size_t i = 0; i < 16; ++i) {
    if (!std::isfinite(m[i])) return fail("element " + std::to_string(i) + " is not finite");
  }
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  }
  if (std::fabs(M(3, 0)) > tolerance || std::fabs(M(3, 1)) > tolerance ||
      std::fabs(M(3, 2)) > tolerance || std::fabs(M(3, 3) - 1.0) > tolerance) {
    return fail("last row is " + fmt(M(3, 0)) + " " + fmt(M(3, 1)) + " " + fmt(M(3, 2)) + " " +
                fmt(M(3, 3)) + ", must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > tolerance) return fail("rotation not orthonormal: |R^T R - I| = " + fmt(off));
  const double det = R.determinant();
  if (std::fabs(det - 1.0) > tolerance) return fail("det = " + fmt(det) + ", must be +1");
  Pose T = Pose::Identity();
  // The numbers are kept as written (not re-orthonormalised), so a file rewrites unchanged.
  T.linear() = R;
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

Pose meanRigidPose(const std::vector<Pose>& poses) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond ref(poses.front().linear());
  for (const Pose& T : poses) {
    t += T.translation();
    Eigen::Quaterniond qi(T.linear());
    if (qi.dot(ref) < 0) qi.coeffs() = -qi.coeffs();
    q += qi.coeffs();
  }
  Pose mean = Pose::Identity();
  mean.translation() = t / static_cast<double>(poses.size());
  mean.linear() = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
  return mean;
}

}  // namespace phenoarm::core
