// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/safety_volume.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace phenoarm::devices {

namespace {

using core::ErrorCode;
using core::makeError;

std::string mm(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f, %.1f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

core::Status checkBody(const char* body, const Eigen::Vector3d& p, double clearance,
                       const SafetyBox& box, const KeepOutCylinder& cyl) {
  if (!p.allFinite())
    return makeError(ErrorCode::InvalidInput, std::string("Target refused: the ") + body +
                                                  " position is not a finite number.");
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (p[i] - clearance < box.min_m[i] || p[i] + clearance > box.max_m[i]) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "Target refused: the %s at %s (clearance %.0f mm) leaves the safe working "
                    "volume on %s (%.0f .. %.0f mm); choose a target inside it.",
                    body, mm(p).c_str(), clearance * 1e3, kAxis[i], box.min_m[i] * 1e3,
                    box.max_m[i] * 1e3);
      return makeError(ErrorCode::InvalidInput, buf);
    }
  }
  const double radial = (p.head<2>() - cyl.centre_xy_m).norm();
  const bool overlaps_height = p.z() + clearance > cyl.z_min_m && p.z() - clearance < cyl.z_max_m;
  if (cyl.radius_m > 0 && overlaps_height && radial < cyl.radius_m + clearance) {
    char buf[220];
    std::snprintf(buf, sizeof buf,
                  "Target refused: the %s at %s comes within %.0f mm of the plant axis, inside "
                  "the keep-out cylinder (radius %.0f mm + clearance %.0f mm); move the view "
                  "farther from the plant.",
                  body, mm(p).c_str(), radial * 1e3, cyl.radius_m * 1e3, clearance * 1e3);
    return makeError(ErrorCode::InvalidInput, buf);
  }
  return core::Ok{};
}

}  // namespace

SafetyConfig defaultSafetyConfig() {
  SafetyConfig c;
  c.flange_box.min_m = Eigen::Vector3d(-0.330, -0.642, 0.0);
  c.flange_box.max_m = Eigen::Vector3d(0.642, 0.642, 0.859);
  c.camera_box = c.flange_box;
  c.T_flange_camera = core::Pose::Identity();
  c.T_flange_camera.translation() = Eigen::Vector3d(0, 0, 0.100);
  c.plant.centre_xy_m = Eigen::Vector2d(0.675, 0.0);
  c.plant.radius_m = 0.125;
  c.plant.z_min_m = 0.0;
  c.plant.z_max_m = 0.900;
  return c;
}

core::Status validateSafetyConfig(const SafetyConfig& c) {
  auto bad = [](const std::string& what) {
    return makeError(ErrorCode::InvalidInput, "Safety configuration: " + what + ".");
  };
  for (const SafetyBox* b : {&c.flange_box, &c.camera_box}) {
    if (!b->min_m.allFinite() || !b->max_m.allFinite() ||
        (b->min_m.array() >= b->max_m.array()).any())
      return bad(std::string(b == &c.flange_box ? "flange" : "camera") +
                 " box min must be below max on every axis");
  }
  if (!std::isfinite(c.flange_clearance_m) || c.flange_clearance_m < 0 ||
      !std::isfinite(c.camera_clearance_m) || c.camera_clearance_m < 0)
    return bad("clearances must be finite and >= 0");
  if (!std::isfinite(c.plant.radius_m) || c.plant.radius_m < 0 ||
      !(c.plant.z_min_m <= c.plant.z_max_m))
    return bad("plant cylinder needs radius >= 0 and z_min <= z_max");
  if (c.max_override_percent < 1 || c.max_override_percent > 100)
    return bad("max_override_percent must be 1..100");
  return core::Ok{};
}

core::Status checkSafeTarget(const SafetyConfig& c, const core::Pose& T_base_flange) {
  if (auto v = validateSafetyConfig(c); !v) return v;
  if (auto s = checkBody("flange", T_base_flange.translation(), c.flange_clearance_m, c.flange_box,
                         c.plant);
      !s)
    return s;
  const core::Pose T_base_camera = T_base_flange * c.T_flange_camera;
  return checkBody("camera", T_base_camera.translation(), c.camera_clearance_m, c.camera_box,
                   c.plant);
}

core::Status checkSafeOverride(const SafetyConfig& c, int override_percent) {
  if (override_percent < 1 || override_percent > c.max_override_percent)
    return makeError(ErrorCode::InvalidInput, "Speed override " + std::to_string(override_percent) +
                                                  " % refused: the station allows 1 .. " +
                                                  std::to_string(c.max_override_percent) + " %.");
  return core::Ok{};
}

}  // namespace phenoarm::devices
