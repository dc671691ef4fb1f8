// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/pose_set_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace phenoarm::calib {

core::Status checkPoseSet(const std::vector<core::Pose>& T_base_flange,
                          const PoseSetCheckParams& params) {
  const std::size_t n = T_base_flange.size();
  if (n < 3) {
    return core::makeError(
        core::ErrorCode::InvalidInput,
        "hand-eye calibration needs at least 3 arm poses (10 or more recommended), got " +
            std::to_string(n) + "; add poses tilted about different axes");
  }
  constexpr double kDeg = M_PI / 180.0;
  // Axes of every pairwise relative rotation, in the flange frame of the first pose of the pair.
  std::vector<Eigen::Vector3d> axes;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::AngleAxisd rel(T_base_flange[i].linear().transpose() *
                                  T_base_flange[j].linear());
      if (rel.angle() >= params.min_rotation_deg * kDeg) axes.push_back(rel.axis());
    }
  }
  if (axes.empty()) {
    return core::makeError(
        core::ErrorCode::InvalidInput,
        "the arm poses differ only by translation (no two orientations differ by " +
            std::to_string(params.min_rotation_deg) +
            " degrees or more); the flange-to-camera rotation cannot be found: add poses that tilt "
            "the "
            "camera by 15-30 degrees about at least two different axes");
  }
  double spread = 0.0;
  for (const Eigen::Vector3d& a : axes) {
    for (const Eigen::Vector3d& b : axes) {
      // Parallel and anti-parallel axes are the same axis.
      spread = std::max(spread, std::asin(std::min(1.0, a.cross(b).norm())));
    }
  }
  if (spread < params.min_axis_spread_deg * kDeg) {
    const Eigen::Vector3d& a = axes.front();
    char axis[96];
    std::snprintf(axis, sizeof axis, "[%.2f, %.2f, %.2f]", a.x(), a.y(), a.z());
    return core::makeError(
        core::ErrorCode::InvalidInput,
        std::string("all arm poses rotate about one axis (flange frame ") + axis +
            "); the translation along that axis cannot be found: add poses tilted "
            "about a perpendicular axis");
  }
  return core::Ok{};
}

}  // namespace phenoarm::calib
