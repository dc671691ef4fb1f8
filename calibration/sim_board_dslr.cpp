// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/sim_board_dslr.h"

#include <cmath>

namespace phenoarm::calib {

namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kBoardCentreBase(0.15, -0.30, -0.25);
constexpr double kBoardTiltDeg = 10.0;

// Horizontal unit vector from the board centre towards the J1 axis.
Eigen::Vector3d towardsArm() {
  return Eigen::Vector3d(-kBoardCentreBase.x(), -kBoardCentreBase.y(), 0).normalized();
}

}  // namespace

ChessboardSpec simCalibrationBoard() {
  ChessboardSpec b;
  b.square_m = 0.016;
  return b;
}

Eigen::Vector3d simCalibrationBoardNormal() {
  return std::cos(kBoardTiltDeg * kDeg) * Eigen::Vector3d::UnitZ() +
         std::sin(kBoardTiltDeg * kDeg) * towardsArm();
}

core::Pose simCalibrationBoardPose() {
  // Board z points into the face's back (ChessboardSpec), x along the horizontal tilt axis.
  const Eigen::Vector3d z = -simCalibrationBoardNormal();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(towardsArm()).normalized();
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  // Place the origin (first inner corner) so that the board centre lands on kBoardCentreBase.
  const cv::Point3d c = simCalibrationBoard().centre();
  T.translation() = kBoardCentreBase - T.linear() * Eigen::Vector3d(c.x, c.y, c.z);
  return T;
}

core::Pose perturbedMounting(const core::Pose& nominal, const Eigen::Vector3d& offset_m,
                             const Eigen::Vector3d& rotation_rad) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rotation_rad.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rotation_rad.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rotation_rad.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  core::Pose T = nominal;
  T.linear() = R * nominal.linear();
  T.translation() = nominal.translation() + offset_m;
  return T;
}

core::Result<devices::DslrImage> SimBoardDslr::capture() {
  auto T_base_flange = flange_pose_();
  if (!T_base_flange)
    return core::makeError(core::ErrorCode::Device,
                           "The simulated DSLR cannot tell where the arm stands, so it cannot "
                           "render the board: " +
                               T_base_flange.error().message);
  const core::Pose T_dslr_board =
      (*T_base_flange * opt_.T_flange_dslr).inverse() * opt_.T_base_board;
  ChessboardRenderParams render = opt_.render;
  render.seed = opt_.render.seed + sequence_;
  const cv::Mat grey = renderChessboard(opt_.board, T_dslr_board, opt_.camera, render);
  devices::DslrImage out;
  out.rgb = core::Image8::zeros(grey.cols, grey.rows, 3);
  for (int y = 0; y < grey.rows; ++y) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x)
      for (int c = 0; c < 3; ++c) out.rgb.at(x, y, c) = row[x];
  }
  const SimCamera& k = opt_.camera;
  out.metadata.camera = "sim";
  out.metadata.sequence = sequence_++;
  out.metadata.intrinsics = devices::DslrIntrinsics{k.width, k.height, k.fx, k.fy, k.cx, k.cy};
  return out;
}

}  // namespace phenoarm::calib
