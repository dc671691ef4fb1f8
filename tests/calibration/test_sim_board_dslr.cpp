// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/sim_board_dslr.h"

#include <gtest/gtest.h>

#include <cmath>

#include "calibration/dslr_hand_eye.h"
#include "calibration/view_plan.h"
#include "core/thesis_mountings.h"

namespace phenoarm::calib {
namespace {

constexpr double kDeg = M_PI / 180.0;

cv::Mat grey(const devices::DslrImage& im) {
  cv::Mat g(im.rgb.height, im.rgb.width, CV_8UC1);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x) g.at<std::uint8_t>(y, x) = im.rgb.at(x, y, 0);
  return g;
}

TEST(SimBoardDslr, BoardStandsWhereDocumented) {
  const core::Pose T = simCalibrationBoardPose();
  const cv::Point3d c = simCalibrationBoard().centre();
  const Eigen::Vector3d centre = T * Eigen::Vector3d(c.x, c.y, c.z);
  EXPECT_LT((centre - Eigen::Vector3d(0.15, -0.30, -0.25)).norm(), 1e-12);
  // The face looks up, tilted 10 degrees from vertical; board z points into its back.
  const Eigen::Vector3d n = simCalibrationBoardNormal();
  EXPECT_NEAR(std::acos(n.z()) / kDeg, 10.0, 1e-9);
  EXPECT_LT((T.linear().col(2) + n).norm(), 1e-12);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  // Tilted towards the arm: the normal's horizontal part points back at the J1 axis.
  EXPECT_LT(n.head<2>().dot(centre.head<2>()), 0.0);
}

TEST(SimBoardDslr, PerturbedMountingRotatesAboutFlangeAxesThenOffsets) {
  // A quarter turn about z maps the nominal's x axis onto y; the offset adds in the flange frame.
  const core::Pose nominal = core::thesisFlangeDslr();
  const core::Pose T = perturbedMounting(nominal, Eigen::Vector3d(0.001, 0.002, 0.003),
                                         Eigen::Vector3d(0, 0, 90 * kDeg));
  EXPECT_LT((T.linear().col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);  // nominal x is -x
  EXPECT_LT((T.translation() - nominal.translation() - Eigen::Vector3d(0.001, 0.002, 0.003)).norm(),
            1e-12);
}

TEST(SimBoardDslr, RendersTheBoardFromThePoseTheArmReports) {
  // The camera planned straight above the board at 0.5 m, flange pose through the true mounting:
  // the full board must be detected, centred in the image within the principal point offset.
  SimBoardDslrOptions o;
  o.T_flange_dslr = core::thesisFlangeDslr();
  ViewPlanParams plan;
  plan.count = 1;
  plan.distance_m = 0.5;
  const cv::Point3d c = o.board.centre();
  const Eigen::Vector3d centre = o.T_base_board * Eigen::Vector3d(c.x, c.y, c.z);
  const core::Pose T_base_dslr = planBoardViews(centre, simCalibrationBoardNormal(), plan)[0];
  const core::Pose flange = T_base_dslr * o.T_flange_dslr.inverse();
  int asked = 0;
  SimBoardDslr dslr(o, [&]() -> core::Result<core::Pose> {
    ++asked;
    return flange;
  });
  auto shot = dslr.capture();
  ASSERT_TRUE(shot.ok());
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(shot->rgb.width, o.camera.width);
  const std::vector<cv::Point2f> corners = detectBoardCorners(grey(*shot), o.board);
  ASSERT_EQ(corners.size(), 54u);
  cv::Point2f mean(0, 0);
  for (const cv::Point2f& p : corners) mean += p / 54.0f;
  // The optical axis goes through the board centre, which images at the principal point.
  EXPECT_NEAR(mean.x, o.camera.cx, 5.0);
  EXPECT_NEAR(mean.y, o.camera.cy, 5.0);
}

TEST(SimBoardDslr, APoseSourceFailureIsADeviceError) {
  SimBoardDslr dslr({}, []() -> core::Result<core::Pose> {
    return core::makeError(core::ErrorCode::Io, "connection lost");
  });
  auto shot = dslr.capture();
  ASSERT_FALSE(shot.ok());
  EXPECT_EQ(shot.error().code, core::ErrorCode::Device);
  EXPECT_NE(shot.error().message.find("connection lost"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::calib
