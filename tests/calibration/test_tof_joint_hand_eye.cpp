// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_joint_hand_eye.h"

#include <gtest/gtest.h>

#include "tests/calibration/tof_board_fixture.h"

namespace phenoarm::calib {
namespace {

using testing::rotationErrorDeg;
using testing::TofBoardScene;
using testing::translationErrorMm;

// Exact corners of the scene's board seen from the plan's flange poses through `truth`.
std::vector<BoardCornerView> exactViews(const TofBoardScene& s, int count) {
  std::vector<BoardCornerView> views;
  for (const core::Pose& arm : s.armPoses(count)) {
    BoardCornerView v{arm, {}, {}};
    const core::Pose T_tof_board = s.trueTofBoard(arm);
    for (const cv::Point3f& p : s.board.objectPoints()) {
      v.corners_board.emplace_back(p.x, p.y, p.z);
      v.corners_sensor.push_back(T_tof_board * v.corners_board.back());
    }
    views.push_back(std::move(v));
  }
  return views;
}

TEST(TofJointHandEye, ConvergesToTheExactMountingAndBoardFromTheDrawing) {
  const TofBoardScene s;
  // Started from the dimension-method mounting, 5.4 mm and 1.4 degrees off.
  const JointHandEyeResult r = solveJointHandEye(exactViews(s, 8), s.nominal);
  // Noise-free corners: the minimum is the truth, up to the solver's tolerance (micrometres).
  EXPECT_LT(translationErrorMm(r.T_flange_sensor, s.truth), 1e-3);
  EXPECT_LT(rotationErrorDeg(r.T_flange_sensor, s.truth), 1e-4);
  EXPECT_LT(translationErrorMm(r.T_base_board, s.T_base_board), 1e-3);
  EXPECT_LT(r.rms_mm, 1e-3);
}

TEST(TofJointHandEye, MeanRigidPoseOfIdenticalPosesIsThatPose) {
  core::Pose T = core::Pose::Identity();
  T.linear() =
      Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.2, 0.9, -0.3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  EXPECT_LT((core::meanRigidPose({T, T, T}).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace phenoarm::calib
