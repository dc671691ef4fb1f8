// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

namespace phenoarm::core {

/// A stem as a straight, possibly tilted cylinder axis: what segmentation finds and what the
/// leaf skeletons and traits are measured against. Base frame, metres.
struct StemAxis {
  Eigen::Vector3d point_base = Eigen::Vector3d::Zero();  ///< axis point at the soil height
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit, pointing up (z > 0)
  double radius_m = 0.0;  ///< mean outer radius of the stem (0: unknown)

  /// The axis point at height z (base frame); direction.z() > 0 by contract.
  Eigen::Vector3d pointAtHeight(double z) const {
    return point_base + direction * ((z - point_base.z()) / direction.z());
  }
  /// Distance of `p` from the axis line.
  double distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - point_base;
    return (d - d.dot(direction) * direction).norm();
  }
};

}  // namespace phenoarm::core
