// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/calibration_store.h"
#include "core/thesis_mountings.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace phenoarm::calib {
namespace {

CalibrationSet sampleCalibration() {
  CalibrationSet c = dimensionMethodDefaults();
  c.dslr.method = "hand_eye_park";
  c.dslr.date = "2026-12-17T19:30:00Z";
  c.dslr.residuals = {{"loo_translation_rms_mm", 0.31}, {"loo_rotation_rms_deg", 0.02}};
  c.dslr_intrinsics = {1500,
                       1000,
                       2083.3,
                       2084.1,
                       751.2,
                       498.7,
                       {-0.1, 0.05, 1e-4, -2e-4, 0.01},
                       "calibrate_camera",
                       "2026-12-17",
                       {{"reprojection_rms_px", 0.12}}};
  return c;
}

TEST(NearestRotation, ThesisTofRotationBecomesOrthonormalAndStaysClose) {
  Eigen::Matrix3d printed;
  printed << -0.9998, 0.0174, -0.0006, -0.0175, -0.9992, 0.0349, 0.0000, 0.0349, 0.9994;
  // The printed matrix is not a rotation: R^T R is off identity by more than rounding to 1e-4.
  EXPECT_GT((printed.transpose() * printed - Eigen::Matrix3d::Identity()).norm(), 1e-4);
  const Eigen::Matrix3d r = core::nearestRotation(printed);
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  // Four printed decimals: each entry may move by about the rounding error, not more.
  EXPECT_LT((r - printed).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(DimensionMethodDefaults, ThesisValuesInMetres) {
  const CalibrationSet c = dimensionMethodDefaults();
  EXPECT_TRUE(
      c.dslr.T_flange_sensor.translation().isApprox(Eigen::Vector3d(0.005213, 0.011129, 0.106025)));
  EXPECT_TRUE(c.dslr.T_flange_sensor.linear().isApprox(
      Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(
      c.tof.T_flange_sensor.translation().isApprox(Eigen::Vector3d(-0.03069, -0.06903, 0.12096)));
  EXPECT_EQ(c.tof.method, "dimension");
}

TEST(CalibrationStore, RoundTripThroughAFile) {
  testing::TempDir dir("calib_store");
  const CalibrationSet c = sampleCalibration();
  const auto path = dir.path() / "sub" / "calibration.json";
  ASSERT_TRUE(writeCalibrationFile(path, c).ok());
  const core::Result<CalibrationSet> back = readCalibrationFile(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  // JSON keeps doubles to full precision, so the transforms come back to rounding error.
  EXPECT_TRUE(back->tof.T_flange_sensor.isApprox(c.tof.T_flange_sensor, 1e-12));
  EXPECT_TRUE(back->dslr.T_flange_sensor.isApprox(c.dslr.T_flange_sensor, 1e-12));
  EXPECT_EQ(back->dslr.method, "hand_eye_park");
  EXPECT_EQ(back->dslr.date, c.dslr.date);
  EXPECT_EQ(back->dslr.residuals, c.dslr.residuals);
  EXPECT_EQ(back->dslr_intrinsics.width, 1500);
  EXPECT_DOUBLE_EQ(back->dslr_intrinsics.fy, 2084.1);
  EXPECT_EQ(back->dslr_intrinsics.distortion, c.dslr_intrinsics.distortion);
  EXPECT_EQ(back->dslr_intrinsics.residuals, c.dslr_intrinsics.residuals);
  EXPECT_EQ(serializeCalibration(*back), serializeCalibration(c));
}

TEST(CalibrationStore, MalformedJsonIsInvalidInput) {
  const auto r = parseCalibration("{\"schema\": ", "cal.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("cal.json"), std::string::npos);
}

TEST(CalibrationStore, MissingFieldIsNamed) {
  nlohmann::json j = nlohmann::json::parse(serializeCalibration(sampleCalibration()));
  j["dslr"].erase("T_flange_sensor");
  const auto r = parseCalibration(j.dump(), "cal.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("dslr.T_flange_sensor"), std::string::npos) << r.error().message;
}

TEST(CalibrationStore, UnknownMethodAndShortDistortionAreRefused) {
  nlohmann::json j = nlohmann::json::parse(serializeCalibration(sampleCalibration()));
  j["tof"]["method"] = "guess";
  auto r = parseCalibration(j.dump(), "cal.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("tof.method"), std::string::npos) << r.error().message;
  j = nlohmann::json::parse(serializeCalibration(sampleCalibration()));
  j["dslr_intrinsics"]["distortion"] = {0.1, 0.2};
  r = parseCalibration(j.dump(), "cal.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("distortion"), std::string::npos) << r.error().message;
}

TEST(CalibrationStore, NewerSchemaIsUnsupported) {
  nlohmann::json j = nlohmann::json::parse(serializeCalibration(sampleCalibration()));
  j["schema"] = "phenoarm.calibration/2";
  const auto r = parseCalibration(j.dump(), "cal.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Unsupported);
}

TEST(CalibrationStore, MissingFileIsNotFound) {
  testing::TempDir dir("calib_store");
  const auto r = readCalibrationFile(dir.path() / "none.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::NotFound);
}

TEST(CalibrationStore, SessionCopyCarriesTheMountings) {
  const CalibrationSet c = sampleCalibration();
  const core::CalibrationInfo info = toSessionCalibration(c, "calibration.json");
  EXPECT_TRUE(info.T_flange_dslr.isApprox(c.dslr.T_flange_sensor));
  EXPECT_TRUE(info.T_flange_tof.isApprox(c.tof.T_flange_sensor));
  EXPECT_EQ(info.dslr_intrinsics.distortion.size(), 5u);
  EXPECT_EQ(info.source, "calibration.json");
}

}  // namespace
}  // namespace phenoarm::calib
