// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/sim_chessboard.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "tests/calibration/board_scene_fixture.h"

namespace phenoarm::calib {
namespace {

std::vector<cv::Point2f> projectCorners(const testing::BoardScene& s,
                                        const core::Pose& T_dslr_board) {
  cv::Mat R, rvec, tvec;
  cv::eigen2cv(Eigen::Matrix3d(T_dslr_board.linear()), R);
  cv::Rodrigues(R, rvec);
  cv::eigen2cv(Eigen::Vector3d(T_dslr_board.translation()), tvec);
  const cv::Matx33d K(s.camera.fx, 0, s.camera.cx, 0, s.camera.fy, s.camera.cy, 0, 0, 1);
  std::vector<cv::Point2f> px;
  cv::projectPoints(s.board.objectPoints(), rvec, tvec, K,
                    std::vector<double>(s.camera.distortion.begin(), s.camera.distortion.end()),
                    px);
  return px;
}

TEST(SimChessboard, DetectedCornersMatchTheProjectedTruthInOrder) {
  // The renderer and OpenCV's projection share the distortion model, so sub-pixel corners of a
  // noisy, blurred image land within a few tenths of a pixel of the true projections; a wrong
  // corner order would put some of them a square (tens of pixels) away.
  const testing::BoardScene s;
  const std::vector<core::Pose> arm = s.armPoses(10);
  for (std::size_t k = 0; k < arm.size(); ++k) {
    const core::Pose T = s.T_dslr_board(arm[k]);
    const cv::Mat img = renderChessboard(s.board, T, s.camera);
    ASSERT_EQ(img.type(), CV_8UC1);
    const std::vector<cv::Point2f> found = detectBoardCorners(img, s.board);
    ASSERT_EQ(found.size(), 54u) << "view " << k;
    const std::vector<cv::Point2f> truth = projectCorners(s, T);
    double worst = 0;
    for (std::size_t i = 0; i < found.size(); ++i)
      worst = std::max(worst, cv::norm(found[i] - truth[i]));
    EXPECT_LT(worst, 0.3) << "view " << k;
  }
}

TEST(SimChessboard, SameSeedSameImage) {
  const testing::BoardScene s;
  const core::Pose T = s.T_dslr_board(s.armPoses(1)[0]);
  const cv::Mat a = renderChessboard(s.board, T, s.camera),
                b = renderChessboard(s.board, T, s.camera);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace phenoarm::calib
