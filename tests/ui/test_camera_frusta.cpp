// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/camera_frusta.h"

#include <cmath>

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "core/units.h"
#include "ui/point_colours.h"
#include "ui/scene_cloud.h"

namespace phenoarm::ui {
namespace {

// A camera 0.5 m up at (0.2, -0.1), looking along base +x with the image top at base +z:
// tof +z (optical axis) along base +x, tof +x (image right) along base -y, tof +y (image
// bottom) along base -z.
core::Pose lookingAlongX() {
  core::Pose T = core::Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.2, -0.1, 0.5);
  return T;
}

double deg(double rad) {
  return rad / core::kRadPerDeg;
}

TEST(CameraFrustum, ApexAtTheCameraCentreAndFarCornersAtTheFieldOfView) {
  const core::Pose T = lookingAlongX();
  const FrustumParams params;  // the SR4000: 43.6 x 34.6 degrees, 0.12 m deep
  const Frustum f = tofFrustum(T, params);
  EXPECT_TRUE(f.apex.isApprox(Eigen::Vector3d(0.2, -0.1, 0.5), 1e-12));
  // Seen from the camera looking along +x with +z up, image left is base +y and image top
  // base +z: top left, top right, bottom right, bottom left.
  const double sign_y[4] = {+1, -1, -1, +1};
  const double sign_z[4] = {+1, +1, -1, -1};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d v = f.far_corners[k] - f.apex;
    EXPECT_NEAR(v.x(), 0.12, 1e-12) << "corner " << k << " not at the frustum depth";
    // Each corner sits half the field of view off the optical axis, horizontally and
    // vertically: atan(|v_y| / depth) = 43.6 / 2, atan(|v_z| / depth) = 34.6 / 2 degrees.
    EXPECT_NEAR(deg(std::atan2(std::abs(v.y()), v.x())), 21.8, 1e-9) << "corner " << k;
    EXPECT_NEAR(deg(std::atan2(std::abs(v.z()), v.x())), 17.3, 1e-9) << "corner " << k;
    EXPECT_GT(sign_y[k] * v.y(), 0.0) << "corner " << k << " on the wrong side";
    EXPECT_GT(sign_z[k] * v.z(), 0.0) << "corner " << k << " on the wrong side";
  }
  // The left and right edges span the full horizontal field of view.
  const Eigen::Vector3d left = (f.far_corners[0] + f.far_corners[3]) / 2 - f.apex;
  const Eigen::Vector3d right = (f.far_corners[1] + f.far_corners[2]) / 2 - f.apex;
  EXPECT_NEAR(deg(std::acos(left.normalized().dot(right.normalized()))), 43.6, 1e-9);
}

TEST(CameraFrustum, FollowsAnyCameraRotationAndDepth) {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(-0.3, 0.4, 0.9);
  const FrustumParams params{50.0, 40.0, 0.3};
  const Frustum f = tofFrustum(T, params);
  const Eigen::Vector3d axis = T.linear().col(2);  // the optical axis in the base frame
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d v = f.far_corners[k] - f.apex;
    EXPECT_NEAR(v.dot(axis), 0.3, 1e-12) << "corner " << k;
    const double x = v.dot(T.linear().col(0)), y = v.dot(T.linear().col(1));
    EXPECT_NEAR(deg(std::atan(std::abs(x) / 0.3)), 25.0, 1e-9) << "corner " << k;
    EXPECT_NEAR(deg(std::atan(std::abs(y) / 0.3)), 20.0, 1e-9) << "corner " << k;
  }
}

TEST(CameraFrustum, PolyDataHasEightLinesPerViewInThatViewsColour) {
  core::Pose second = lookingAlongX();
  second.translation().y() += 0.3;
  const auto data = makeFrustaPolyData({lookingAlongX(), second});
  // Four edges from the apex and four round the far face per view.
  EXPECT_EQ(data->GetLines()->GetNumberOfCells(), 16);
  vtkDataArray* colours = data->GetPointData()->GetScalars();
  ASSERT_NE(colours, nullptr);
  ASSERT_EQ(colours->GetNumberOfTuples(), data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) {
    const Rgb want = paletteColour(i < data->GetNumberOfPoints() / 2 ? 0 : 1);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(colours->GetComponent(i, c), want[c]) << "point " << i;
  }
  // The first segment starts at the first view's apex.
  double p[3];
  data->GetPoint(0, p);
  EXPECT_TRUE(Eigen::Vector3d(p[0], p[1], p[2]).isApprox(lookingAlongX().translation(), 1e-6));
}

TEST(FlangeAxes, OriginAtTheFlangeAndAxesAlongItsFrame) {
  // A session of one view with a camera mounted off the flange: the scene's flange pose is
  // the manifest's, and T_base_tof * T_flange_tof^-1 gives it back.
  core::LoadedSession session;
  core::ViewRecord record;
  record.file = "views/view_00.pcd";
  record.T_base_flange = lookingAlongX();
  session.manifest.views.push_back(record);
  core::Pose T_flange_tof = core::Pose::Identity();
  T_flange_tof.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_flange_tof.translation() = Eigen::Vector3d(0.0, 0.06, 0.08);
  session.manifest.calibration.T_flange_tof = T_flange_tof;
  session.views.emplace_back();
  const SceneCloud scene = buildSceneCloud(session);
  ASSERT_EQ(scene.T_base_flange.size(), 1u);
  ASSERT_EQ(scene.T_base_tof.size(), 1u);
  EXPECT_TRUE(scene.T_base_flange[0].isApprox(record.T_base_flange, 1e-12));
  EXPECT_TRUE((scene.T_base_tof[0] * T_flange_tof.inverse()).isApprox(record.T_base_flange, 1e-12));
  EXPECT_FALSE(scene.T_base_tof[0].translation().isApprox(record.T_base_flange.translation(), 1e-3))
      << "the camera offset must move the camera away from the flange, or the test shows nothing";

  const AxesTriad axes = poseAxes(scene.T_base_flange[0], 0.05);
  EXPECT_TRUE(axes.origin.isApprox(Eigen::Vector3d(0.2, -0.1, 0.5), 1e-12));
  // The flange's x, y, z are base -y, -z, +x (lookingAlongX), 50 mm each.
  EXPECT_TRUE((axes.tips[0] - axes.origin).isApprox(Eigen::Vector3d(0, -0.05, 0), 1e-12));
  EXPECT_TRUE((axes.tips[1] - axes.origin).isApprox(Eigen::Vector3d(0, 0, -0.05), 1e-12));
  EXPECT_TRUE((axes.tips[2] - axes.origin).isApprox(Eigen::Vector3d(0.05, 0, 0), 1e-12));

  const auto data = makeAxesPolyData(scene.T_base_flange, 0.05);
  EXPECT_EQ(data->GetLines()->GetNumberOfCells(), 3);
  double p[3];
  data->GetPoint(0, p);
  EXPECT_TRUE(Eigen::Vector3d(p[0], p[1], p[2]).isApprox(axes.origin, 1e-6));
}

}  // namespace
}  // namespace phenoarm::ui
