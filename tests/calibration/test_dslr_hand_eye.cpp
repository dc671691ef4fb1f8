// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/dslr_hand_eye.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "tests/calibration/board_scene_fixture.h"

namespace phenoarm::calib {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double translationErrorMm(const core::Pose& a, const core::Pose& b) {
  return (a.translation() - b.translation()).norm() * 1e3;
}
double rotationErrorDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * kRadToDeg;
}

// Renderings of the default scene shared by the tests (rendering is the slow part). View k of
// the plan does not depend on the count, so the short set is the start of the long one.
const std::vector<BoardImage>& sceneImages() {
  static const std::vector<BoardImage> images = testing::BoardScene().images(14);
  return images;
}
const std::vector<BoardImage>& fewSceneImages() {
  static const std::vector<BoardImage> images = testing::BoardScene().images(6);
  return images;
}

TEST(DslrHandEye, RecoversTheTrueMountingFromNoisyImages) {
  const testing::BoardScene scene;
  // The nominal mounting is ~4 mm and 1.5 degrees off the truth, so recovering the truth
  // within 1 mm and 0.1 degree shows the calibration measured it rather than echoing the drawing.
  ASSERT_GT(translationErrorMm(scene.T_flange_dslr_nominal, scene.T_flange_dslr_true), 3.0);
  ASSERT_GT(rotationErrorDeg(scene.T_flange_dslr_nominal, scene.T_flange_dslr_true), 1.0);

  const core::Result<DslrHandEyeResult> r = calibrateDslrHandEye(sceneImages());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->used.size(), 14u);
  EXPECT_TRUE(r->skipped.empty());
  // Sub-pixel corners on 2 grey-level noise and 0.7 px blur: well under a pixel.
  EXPECT_LT(r->reprojection_rms_px, 0.3);
  // Intrinsics from 14 views: focal length within 0.5 % of the true 2083.3 px.
  EXPECT_NEAR(r->intrinsics.fx, scene.camera.fx, 0.005 * scene.camera.fx);
  EXPECT_NEAR(r->intrinsics.fy, scene.camera.fy, 0.005 * scene.camera.fy);
  ASSERT_EQ(r->methods.size(), 5u);
  for (const HandEyeMethodResult& m : r->methods) {
    if (!m.failure.empty()) {
      std::printf("%-10s  failed: %s\n", m.method.c_str(), m.failure.c_str());
      continue;
    }
    std::printf("%-10s  error %.3f mm %.4f deg   loo %.3f mm %.4f deg   spread %.3f mm %.4f deg\n",
                m.method.c_str(), translationErrorMm(m.T_flange_dslr, scene.T_flange_dslr_true),
                rotationErrorDeg(m.T_flange_dslr, scene.T_flange_dslr_true),
                m.loo_translation_rms_mm, m.loo_rotation_rms_deg, m.spread_translation_rms_mm,
                m.spread_rotation_rms_deg);
  }
  const HandEyeMethodResult& best = r->methods[r->best];
  std::printf("chosen: %s\n", best.method.c_str());
  EXPECT_LT(translationErrorMm(best.T_flange_dslr, scene.T_flange_dslr_true), 1.0) << best.method;
  EXPECT_LT(rotationErrorDeg(best.T_flange_dslr, scene.T_flange_dslr_true), 0.1) << best.method;
  // The residuals measure consistency: with errors this small they stay within a few mm.
  EXPECT_LT(best.loo_translation_rms_mm, 3.0);
  const MountingCalibration m = r->bestMounting("2026-12-17");
  EXPECT_EQ(m.method, "hand_eye_" + best.method);
  EXPECT_EQ(m.residuals.count("loo_translation_rms_mm"), 1u);
}

TEST(DslrHandEye, BlankAndBlurredImagesAreListedAndSkipped) {
  std::vector<BoardImage> images = fewSceneImages();
  // A sharp but empty view (sensor noise on the bare table): passes the blur check, no board.
  cv::Mat blank(1000, 1500, CV_8UC1);
  cv::randn(blank, 110, 4);
  images.push_back({"blank", blank, images[0].T_base_flange});
  cv::Mat blurred;
  cv::GaussianBlur(images[1].image, blurred, cv::Size(0, 0), 12.0);
  images.push_back({"blurred", blurred, images[1].T_base_flange});
  const core::Result<DslrHandEyeResult> r = calibrateDslrHandEye(images);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->skipped.size(), 2u);
  EXPECT_EQ(r->skipped[0].name, "blank");
  EXPECT_EQ(r->skipped[0].reason, "board not found");
  EXPECT_EQ(r->skipped[1].name, "blurred");
  EXPECT_NE(r->skipped[1].reason.find("blurred"), std::string::npos) << r->skipped[1].reason;
  EXPECT_EQ(r->used.size(), 6u);
}

TEST(DslrHandEye, SharpBoardScoresAboveTheBlurThresholdAndDefocusedBelow) {
  const DslrHandEyeParams p;
  const cv::Mat& sharp = fewSceneImages()[0].image;
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, cv::Size(0, 0), 12.0);
  std::printf("laplacian variance: sharp %.1f, blurred %.1f\n", laplacianVariance(sharp),
              laplacianVariance(blurred));
  EXPECT_GT(laplacianVariance(sharp), p.min_laplacian_variance);
  EXPECT_LT(laplacianVariance(blurred), p.min_laplacian_variance);
}

TEST(DslrHandEye, DegeneratePoseSetIsRefused) {
  // The same image content with arm poses that only translate: AX = XB cannot fix the rotation.
  std::vector<BoardImage> images(fewSceneImages().begin(), fewSceneImages().begin() + 5);
  for (std::size_t i = 0; i < images.size(); ++i) {
    images[i].T_base_flange = images[0].T_base_flange;
    images[i].T_base_flange.translation().x() += 0.02 * static_cast<double>(i);
  }
  const core::Result<DslrHandEyeResult> r = calibrateDslrHandEye(images);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("tilt"), std::string::npos) << r.error().message;
}

TEST(DslrHandEye, TooFewUsableImagesIsRefusedWithTheList) {
  std::vector<BoardImage> images(fewSceneImages().begin(), fewSceneImages().begin() + 2);
  images.push_back(
      {"blank", cv::Mat(1000, 1500, CV_8UC1, cv::Scalar(110)), images[0].T_base_flange});
  const core::Result<DslrHandEyeResult> r = calibrateDslrHandEye(images);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("blank"), std::string::npos) << r.error().message;
}

TEST(DslrHandEye, BoardWithAmbiguousCornerOrderIsRefused) {
  // 8 x 6 corners: the board looks the same turned by 180 degrees, so corner 0 is not defined.
  DslrHandEyeParams p;
  p.board.inner_cols = 8;
  const core::Result<DslrHandEyeResult> r = calibrateDslrHandEye({}, p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("9 x 6"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace phenoarm::calib
