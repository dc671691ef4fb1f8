// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/view_plan.h"

#include <cmath>

namespace phenoarm::calib {

std::vector<core::Pose> planBoardViews(const Eigen::Vector3d& target, const Eigen::Vector3d& up_in,
                                       const ViewPlanParams& p) {
  constexpr double kDeg = M_PI / 180.0;
  const Eigen::Vector3d up = up_in.normalized();
  // Two directions across the normal to spread the views around it.
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  std::vector<core::Pose> views;
  for (int k = 0; k < p.count; ++k) {
    const double tilt = k == 0 ? 0.0 : p.max_tilt_deg * kDeg * ((k - 1) % 3 + 1) / 3.0;
    const double azimuth = k * 137.5 * kDeg;  // golden angle: no two views share a direction
    const double roll = (k % 2 == 0 ? 1.0 : -1.0) * p.max_roll_deg * kDeg * ((k % 4) + 1) / 4.0;
    const Eigen::Vector3d dir =
        std::cos(tilt) * up + std::sin(tilt) * (std::cos(azimuth) * e1 + std::sin(azimuth) * e2);
    const Eigen::Vector3d z = -dir;  // optical axis towards the target
    const Eigen::Vector3d x0 = e1 - e1.dot(z) * z;
    Eigen::Matrix3d R;
    R.col(0) = x0.normalized();
    R.col(2) = z;
    R.col(1) = z.cross(R.col(0));
    core::Pose T = core::Pose::Identity();
    T.linear() = R * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = target + p.distance_m * dir;
    views.push_back(T);
  }
  return views;
}

}  // namespace phenoarm::calib
