// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_hand_eye.h"

#include <gtest/gtest.h>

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

// Twelve noisy frames of the calibrate command's plan (rendering is the slow part).
const std::vector<TofBoardFrame>& frames() {
  static const std::vector<TofBoardFrame> f = scene().frames(scene().armPoses(12), 7);
  return f;
}

const core::Result<TofHandEyeResult>& calibration() {
  static const core::Result<TofHandEyeResult> r = [] {
    TofHandEyeParams p;
    p.board = scene().board;
    return calibrateTofHandEye(frames(), p);
  }();
  return r;
}

TEST(TofHandEye, RecoversTheTrueMountingFromNoisyFrames) {
  // The dimension-method mounting is 5.4 mm and 1.4 degrees off the truth; recovering the truth
  // well inside that shows the calibration measured it rather than echoing the drawing.
  ASSERT_GT(translationErrorMm(scene().nominal, scene().truth), 5.0);
  ASSERT_GT(rotationErrorDeg(scene().nominal, scene().truth), 1.3);
  const auto& r = calibration();
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->used.size(), 12u);
  EXPECT_TRUE(r->skipped.empty());
  ASSERT_EQ(r->methods.size(), 6u);
  EXPECT_EQ(r->methods.back().method, "joint");
  for (const TofHandEyeMethodResult& m : r->methods) {
    if (!m.failure.empty()) {
      std::printf("%-10s  failed: %s\n", m.method.c_str(), m.failure.c_str());
      continue;
    }
    std::printf("%-10s  error %.3f mm %.4f deg   loo %.3f mm %.4f deg   spread %.3f mm %.4f deg\n",
                m.method.c_str(), translationErrorMm(m.T_flange_tof, scene().truth),
                rotationErrorDeg(m.T_flange_tof, scene().truth), m.loo_translation_rms_mm,
                m.loo_rotation_rms_deg, m.spread_translation_rms_mm, m.spread_rotation_rms_deg);
  }
  const TofHandEyeMethodResult& best = r->methods.at(r->best);
  const double mm = translationErrorMm(best.T_flange_tof, scene().truth);
  const double deg = rotationErrorDeg(best.T_flange_tof, scene().truth);
  std::printf("chosen %s: %.3f mm %.4f deg from the truth; plane %.2f mm, corners %.3f mm RMS\n",
              best.method.c_str(), mm, deg, r->plane_rms_mm, r->corner_fit_rms_mm);
  // Each view's board pose is good to about a millimetre and 0.1-0.2 degree (test_tof_board_view);
  // twelve views average that down. 2 mm and 0.25 degree is what the ToF's 3 mm pixels allow
  // with margin, several times better than the dimension method.
  EXPECT_LT(mm, 2.0);
  EXPECT_LT(deg, 0.25);
  EXPECT_LT(mm, 0.5 * translationErrorMm(scene().nominal, scene().truth));
  EXPECT_LT(deg, 0.5 * rotationErrorDeg(scene().nominal, scene().truth));
  // The board where the joint solve puts it, against where it stands.
  EXPECT_LT(translationErrorMm(r->T_base_board, scene().T_base_board), 3.0);
}

TEST(TofHandEye, BeatsTheVisionOnlyRouteOnTheSameCorners) {
  // The thesis's route: intrinsics from the 176 x 144 amplitude image (cv::calibrateCamera on
  // the same sub-pixel corners), board poses by solvePnP, then AX = XB (Park). PnP's depth
  // comes from the apparent size of an 80 px board, a tenth of a pixel being 0.7 mm at 0.55 m,
  // where the points measure it directly (test_tof_board_view: 5x better per view), so the 3D
  // route should be at least twice closer to the truth.
  const auto& r = calibration();
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const TofBoardView& v : r->views) {
    object.emplace_back();
    for (int i : v.corner_index)
      object.back().push_back(scene().board.objectPoints()[static_cast<std::size_t>(i)]);
    image.push_back(v.corners_px);
  }
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::calibrateCamera(object, image, cv::Size(176, 144), K, dist, rvecs, tvecs);
  std::vector<cv::Mat> Rf, tf, Rb;
  for (std::size_t i = 0; i < r->views.size(); ++i) {
    const core::Pose& T = frames()[i].T_base_flange;
    Rf.push_back((cv::Mat_<double>(3, 3) << T.linear()(0, 0), T.linear()(0, 1), T.linear()(0, 2),
                  T.linear()(1, 0), T.linear()(1, 1), T.linear()(1, 2), T.linear()(2, 0),
                  T.linear()(2, 1), T.linear()(2, 2)));
    tf.push_back(
        (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z()));
    cv::Mat R;
    cv::Rodrigues(rvecs[i], R);
    Rb.push_back(R);
  }
  cv::Mat R, t;
  cv::calibrateHandEye(Rf, tf, Rb, tvecs, R, t, cv::CALIB_HAND_EYE_PARK);
  core::Pose vision = core::Pose::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) vision.linear()(i, j) = R.at<double>(i, j);
    vision.translation()(i) = t.at<double>(i);
  }
  const core::Pose& ours = r->methods.at(r->best).T_flange_tof;
  std::printf("vision only: %.3f mm %.4f deg from the truth; 3D points: %.3f mm %.4f deg\n",
              translationErrorMm(vision, scene().truth), rotationErrorDeg(vision, scene().truth),
              translationErrorMm(ours, scene().truth), rotationErrorDeg(ours, scene().truth));
  EXPECT_LT(translationErrorMm(ours, scene().truth),
            0.5 * translationErrorMm(vision, scene().truth));
}

TEST(TofHandEye, TheStoredMountingCarriesItsResidualsAndTheDimensionDifference) {
  const auto& r = calibration();
  ASSERT_TRUE(r.ok()) << r.error().message;
  const MountingCalibration m = r->bestMounting("2026-12-17", scene().nominal);
  EXPECT_EQ(m.method, "hand_eye_" + r->methods[r->best].method);
  EXPECT_EQ(m.date, "2026-12-17");
  EXPECT_EQ(m.residuals.at("views_used"), 12.0);
  // The difference from the drawing is about the 5.4 mm / 1.4 degree offset that was put in.
  EXPECT_NEAR(m.residuals.at("vs_dimension_mm"), translationErrorMm(scene().nominal, scene().truth),
              2.0);
  EXPECT_NEAR(m.residuals.at("vs_dimension_deg"), rotationErrorDeg(scene().nominal, scene().truth),
              0.25);
  EXPECT_GT(m.residuals.at("loo_translation_rms_mm"), 0.0);
}

TEST(TofHandEye, RefusesPosesThatOnlyTranslate) {
  // The straight view shifted sideways: no rotation, so the mounting's rotation is unknowable.
  std::vector<core::Pose> arm;
  const core::Pose first = scene().armPoses(1).front();
  for (int k = 0; k < 4; ++k) {
    core::Pose T = first;
    T.translation() += Eigen::Vector3d(0.02 * k, -0.015 * k, 0.0);
    arm.push_back(T);
  }
  TofHandEyeParams p;
  p.board = scene().board;
  const auto r = calibrateTofHandEye(scene().frames(arm, 1), p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("translation"), std::string::npos) << r.error().message;
}

TEST(TofHandEye, TooFewFramesWithTheBoardAreRefusedListingTheSkippedOnes) {
  std::vector<TofBoardFrame> few(frames().begin(), frames().begin() + 2);
  TofBoardFrame empty = few.front();
  empty.name = "blank";
  empty.cloud = core::Cloud{};
  few.push_back(empty);
  TofHandEyeParams p;
  p.board = scene().board;
  const auto r = calibrateTofHandEye(few, p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("blank"), std::string::npos) << r.error().message;
}

TEST(TofHandEye, AnAmbiguousBoardIsRefused) {
  TofHandEyeParams p;
  p.board.inner_cols = 4;
  p.board.inner_rows = 4;
  const auto r = calibrateTofHandEye(frames(), p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace phenoarm::calib
