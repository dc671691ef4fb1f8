// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/thesis_mountings.h"

#include <Eigen/SVD>

namespace phenoarm::core {

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  // A reflection (det -1) would be the nearest orthogonal matrix but not a rotation.
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Pose thesisFlangeTof() {
  Eigen::Matrix3d printed;
  printed << -0.9998, 0.0174, -0.0006,  //
      -0.0175, -0.9992, 0.0349,         //
      0.0000, 0.0349, 0.9994;
  Pose T = Pose::Identity();
  T.linear() = nearestRotation(printed);
  T.translation() = Eigen::Vector3d(-30.69, -69.03, 120.96) * 1e-3;
  return T;
}

Pose thesisFlangeDslr() {
  Pose T = Pose::Identity();
  T.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  T.translation() = Eigen::Vector3d(5.213, 11.129, 106.025) * 1e-3;
  return T;
}

}  // namespace phenoarm::core
