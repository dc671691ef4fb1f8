// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_raster.h"

#include <gtest/gtest.h>

#include <cmath>

#include "devices/dslr/sim_leaf_renderer.h"
#include "tests/devices/dslr/flat_leaf_fixture.h"

namespace phenoarm::devices {
namespace {

using testing::kFlatLeafCentre;

TEST(SimPlantRaster, DepthAndSurfaceCoordinatesAreThoseOfTheRayHittingThePlane) {
  auto surface = buildSimPlantSurface(testing::flatLeafPlant(false, 0));
  ASSERT_TRUE(surface.ok()) << surface.error().message;
  // 50 deg from the normal, about the midrib: depth varies across the leaf, so attributes
  // interpolated linearly in the image (not perspective-correctly) would be off by ~0.1 mm
  // inside the 2 x 5 mm triangles.
  const double tilt = 50.0 * M_PI / 180.0;
  const Eigen::Vector3d eye =
      kFlatLeafCentre + 0.2 * Eigen::Vector3d(0, std::sin(tilt), std::cos(tilt));
  const core::Pose T_base_dslr = testing::lookAt(eye, kFlatLeafCentre, Eigen::Vector3d::UnitX());
  const DslrIntrinsics K = SimDslrCamera{}.intrinsics();
  const SimPlantFrame f = rasterizeSimPlant(*surface, T_base_dslr.inverse(), K);
  ASSERT_EQ(f.width, K.width);
  ASSERT_EQ(f.height, K.height);

  const double base_x = kFlatLeafCentre.x() - 0.15, plane_z = kFlatLeafCentre.z();
  int leaf = 0;
  for (int y = 0; y < K.height; y += 7) {
    for (int x = 0; x < K.width; x += 7) {
      const std::size_t i = static_cast<std::size_t>(y) * K.width + x;
      // The ray through the pixel centre, scaled to unit depth, meets the leaf's plane at
      // depth t: the pinhole's own geometry.
      const Eigen::Vector3d dir =
          T_base_dslr.linear() * Eigen::Vector3d((x - K.cx) / K.fx, (y - K.cy) / K.fy, 1.0);
      const double t = (plane_z - eye.z()) / dir.z();
      const Eigen::Vector3d p = eye + t * dir;
      const bool on_leaf = std::abs(p.y()) < testing::kFlatLeafWidthM / 2 - 1e-4 &&
                           p.x() > base_x + 1e-4 && p.x() < base_x + 0.27;  // before the taper
      const bool off_leaf = std::abs(p.y()) > testing::kFlatLeafWidthM / 2 + 1e-4;
      if (off_leaf) {
        EXPECT_EQ(f.label[i], core::kLabelBackground) << x << "," << y;
        EXPECT_TRUE(std::isinf(f.depth[i]));
      }
      if (!on_leaf) continue;
      ++leaf;
      ASSERT_EQ(f.label[i], core::leafLabel(1)) << x << "," << y;
      EXPECT_NEAR(f.depth[i], t, 1e-5) << x << "," << y;  // float vertices
      EXPECT_NEAR(f.surface_mm[i].x(), (p.x() - base_x) * 1e3, 0.01) << x << "," << y;
      EXPECT_NEAR(f.surface_mm[i].y(), p.y() * 1e3, 0.01) << x << "," << y;
      // The plane's normal, seen from the camera: +-z of the base in the camera frame.
      EXPECT_NEAR(std::abs(f.normal_dslr[i].dot(
                      (T_base_dslr.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>())),
                  1.0f, 1e-4f);
    }
  }
  EXPECT_GT(leaf, 500);  // the samples really cover the leaf
}

TEST(SimPlantRaster, TrianglesTooNearTheLensAreLeftOut) {
  auto surface = buildSimPlantSurface(testing::flatLeafPlant(false, 0));
  ASSERT_TRUE(surface.ok());
  // 10 mm above the leaf, looking down: every vertex is at depth 10 mm, nearer than
  // kSimDslrNearM.
  const core::Pose T = testing::lookAt(kFlatLeafCentre + Eigen::Vector3d(0, 0, 0.01),
                                       kFlatLeafCentre, Eigen::Vector3d::UnitX());
  const SimPlantFrame f = rasterizeSimPlant(*surface, T.inverse(), SimDslrCamera{}.intrinsics());
  for (std::uint32_t label : f.label) ASSERT_EQ(label, core::kLabelBackground);
}

}  // namespace
}  // namespace phenoarm::devices
