// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_board_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>

#include "tests/calibration/tof_board_fixture.h"

namespace phenoarm::calib {
namespace {

using testing::rotationErrorDeg;
using testing::TofBoardScene;
using testing::translationErrorMm;

const TofBoardScene& scene() {
  static const TofBoardScene s;
  return s;
}

// The view straight above the board (view 0 of the plan).
const core::Pose& straightView() {
  static const core::Pose T = scene().armPoses(1).front();
  return T;
}

// The xyz of a corner read the naive way: bilinear interpolation of its four pixels' points.
Eigen::Vector3d interpolatedXyz(const core::Cloud& c, cv::Point2f p) {
  const int c0 = static_cast<int>(std::floor(p.x)), r0 = static_cast<int>(std::floor(p.y));
  const double fu = p.x - c0, fv = p.y - r0;
  const auto at = [&](int dc, int dr) {
    const core::TofPoint& q =
        c.at(static_cast<std::uint32_t>(c0 + dc), static_cast<std::uint32_t>(r0 + dr));
    return Eigen::Vector3d(q.x, q.y, q.z);
  };
  return (1 - fu) * (1 - fv) * at(0, 0) + fu * (1 - fv) * at(1, 0) + (1 - fu) * fv * at(0, 1) +
         fu * fv * at(1, 1);
}

TEST(TofBoardView, FindsTheBoardAndItsPoseInMetricUnits) {
  const core::Cloud cloud = scene().render(straightView(), 11);
  const auto view = measureTofBoard(cloud, scene().board);
  ASSERT_TRUE(view.ok()) << view.error().message;
  // All 5 x 4 corners lie well inside the board, so every one has four valid neighbours.
  EXPECT_EQ(view->corners_tof.size(), 20u);
  // The plane's points scatter by the simulated range noise: 4 mm * 0.55^1.5 = 1.6 mm (the
  // dark squares' weaker return is still above the 1000-unit noise reference), within 30 %.
  const double sigma_mm = 4.0 * std::pow(kTofBoardDistanceM, 1.5);
  EXPECT_NEAR(view->plane_rms_mm, sigma_mm, 0.3 * sigma_mm);
  // Thousands of points fix the plane; the corners' rays, a tenth of a pixel (0.25 mm), the
  // rest: the board pose within 1.5 mm and 0.3 degrees of the truth.
  const core::Pose truth = scene().trueTofBoard(straightView());
  std::printf("board pose error %.3f mm %.4f deg, plane %.2f mm RMS (%d points), fit %.3f mm\n",
              translationErrorMm(view->T_tof_board, truth),
              rotationErrorDeg(view->T_tof_board, truth), view->plane_rms_mm, view->plane_points,
              view->corner_fit_rms_mm);
  EXPECT_LT(translationErrorMm(view->T_tof_board, truth), 1.5);
  EXPECT_LT(rotationErrorDeg(view->T_tof_board, truth), 0.3);
}

TEST(TofBoardView, PlaneCornersAreMuchLessNoisyThanTheCornersOwnPoints) {
  double plane_sq = 0, raw_sq = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const core::Cloud cloud = scene().render(straightView(), seed);
    const auto view = measureTofBoard(cloud, scene().board);
    ASSERT_TRUE(view.ok()) << view.error().message;
    const core::Pose truth = scene().trueTofBoard(straightView());
    const std::vector<cv::Point3f> model = scene().board.objectPoints();
    for (std::size_t i = 0; i < view->corners_tof.size(); ++i) {
      const cv::Point3f& m = model[static_cast<std::size_t>(view->corner_index[i])];
      const Eigen::Vector3d t = truth * Eigen::Vector3d(m.x, m.y, m.z);
      plane_sq += (view->corners_tof[i] - t).squaredNorm();
      raw_sq += (interpolatedXyz(cloud, view->corners_px[i]) - t).squaredNorm();
      ++n;
    }
  }
  const double plane = std::sqrt(plane_sq / n) * 1e3, raw = std::sqrt(raw_sq / n) * 1e3;
  std::printf("corner error: plane %.3f mm RMS, own points %.3f mm RMS\n", plane, raw);
  // Four pixels average the range noise to about 1.6 / 2 mm; the plane removes it, leaving the
  // ray's sub-pixel error: at least twice better.
  EXPECT_LT(plane, 0.5 * raw);
}

TEST(TofBoardView, ThePointsGiveABetterBoardPoseThanTheImageAlone) {
  // The thesis's vision-only route: solvePnP on the same corners with the simulator's exact
  // pinhole (fx = 88 / tan(21.8 deg), fy = 72 / tan(17.3 deg), principal point at the image
  // centre, minus half a pixel for OpenCV's integer pixel centres) -- the best a calibrated
  // 176 x 144 camera can do. Its depth comes from the board's apparent size, 80 px across, so a
  // tenth of a pixel is 0.7 mm; the plane fit measures depth directly.
  const devices::sim::TofCameraParams p;
  const double fx = 0.5 * p.width / std::tan(0.5 * p.hfov_deg * M_PI / 180.0);
  const double fy = 0.5 * p.height / std::tan(0.5 * p.vfov_deg * M_PI / 180.0);
  const cv::Matx33d K(fx, 0, 0.5 * p.width - 0.5, 0, fy, 0.5 * p.height - 0.5, 0, 0, 1);
  double points_sq = 0, pnp_sq = 0;
  const std::vector<core::Pose> arm = scene().armPoses(12);
  for (std::size_t k = 0; k < arm.size(); ++k) {
    const auto view = measureTofBoard(scene().render(arm[k], 40 + k), scene().board);
    ASSERT_TRUE(view.ok()) << view.error().message;
    std::vector<cv::Point3f> object;
    for (int i : view->corner_index)
      object.push_back(scene().board.objectPoints()[static_cast<std::size_t>(i)]);
    cv::Mat rvec, tvec;
    ASSERT_TRUE(cv::solvePnP(object, view->corners_px, K, cv::noArray(), rvec, tvec));
    const core::Pose truth = scene().trueTofBoard(arm[k]);
    const Eigen::Vector3d pnp_t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    points_sq += std::pow(translationErrorMm(view->T_tof_board, truth), 2);
    pnp_sq += std::pow((pnp_t - truth.translation()).norm() * 1e3, 2);
  }
  const double points = std::sqrt(points_sq / 12), pnp = std::sqrt(pnp_sq / 12);
  std::printf("board origin error over 12 views: 3D points %.3f mm RMS, solvePnP %.3f mm RMS\n",
              points, pnp);
  EXPECT_LT(points, 0.5 * pnp);
}

TEST(TofBoardView, ABoardOutOfViewIsNotFound) {
  // Looking 90 degrees away from the board (along the table).
  core::Pose away = straightView();
  away.linear() = away.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  const auto view = measureTofBoard(scene().render(away, 1), scene().board);
  ASSERT_FALSE(view.ok());
  EXPECT_EQ(view.error().code, core::ErrorCode::NotFound);
}

TEST(TofBoardView, AnUnorganisedCloudIsRefused) {
  core::Cloud cloud;
  cloud.width = 100;
  cloud.points.assign(100, core::TofPoint{});
  const auto view = measureTofBoard(cloud, scene().board);
  ASSERT_FALSE(view.ok());
  EXPECT_EQ(view.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(view.error().message.find("organised"), std::string::npos) << view.error().message;
}

TEST(TofBoardView, FitRigidRecoversAKnownTransform) {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -0.2, 0.65);
  std::vector<Eigen::Vector3d> model, measured;
  for (const cv::Point3f& p : scene().board.objectPoints()) {
    model.emplace_back(p.x, p.y, p.z);
    measured.push_back(T * model.back());
  }
  const core::Pose fit = fitRigid(model, measured);
  // Exact points: only rounding remains.
  EXPECT_LT((fit.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace phenoarm::calib
