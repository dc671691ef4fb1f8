// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_dslr.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <iostream>

#include "core/leaf_image_segmentation.h"
#include "core/texture_windows.h"
#include "core/types.h"
#include "tests/devices/dslr/flat_leaf_fixture.h"

namespace phenoarm::devices {
namespace {

using testing::flatLeafPlant;
using testing::lookAt;
constexpr double kWidthM = testing::kFlatLeafWidthM;
const Eigen::Vector3d kCentre = testing::kFlatLeafCentre;

/// The camera straight above `target` at `height`, image x along the leaf (+x).
core::Pose above(const Eigen::Vector3d& target, double height) {
  return lookAt(target + Eigen::Vector3d(0, 0, height), target, Eigen::Vector3d::UnitX());
}

/// A SimPlantDslr whose flange is the camera (identity mounting) at *pose, with steady light.
struct Rig {
  Rig(const sim::MaizePlant& plant, SimPlantDslrOptions o = steady())
      : dslr(
            plant, [this] { return core::Result<core::Pose>(pose); }, o) {}
  static SimPlantDslrOptions steady() {
    SimPlantDslrOptions o;
    o.T_flange_dslr = core::Pose::Identity();
    o.look.lighting_variation = 0;  // no gain, gradient or colour cast: colours compare
    return o;
  }
  core::Pose pose = core::Pose::Identity();
  SimPlantDslr dslr;
};

Eigen::Vector2d project(const core::Pose& T_base_dslr, const Eigen::Vector3d& p_base) {
  const DslrIntrinsics K = SimDslrCamera{}.intrinsics();
  const Eigen::Vector3d p = T_base_dslr.inverse() * p_base;
  return {K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy};
}

bool leafGreen(const core::Image8& img, int x, int y) {
  const int r = img.at(x, y, 0), g = img.at(x, y, 1), b = img.at(x, y, 2);
  return g > r + 20 && g > b + 20;
}

/// Leaf rows of the mask in image column x: the leaf's apparent width there, pixels.
int maskRowsInColumn(const core::Image8& mask, int x) {
  int n = 0;
  for (int y = 0; y < mask.height; ++y) n += mask.at(x, y) > 0;
  return n;
}

TEST(SimPlantDslr, LeafAppearsWhereThePoseProjectsIt) {
  Rig rig(flatLeafPlant(false, 0));
  // 30 mm towards the tip and 10 mm across from the centre, 200 mm up: the axis meets the
  // leaf there, and the centre appears off the image centre where the pinhole puts it.
  const Eigen::Vector3d aim = kCentre + Eigen::Vector3d(0.030, 0.010, 0);
  rig.pose = above(aim, 0.2);
  const auto t0 = std::chrono::steady_clock::now();
  auto shot = rig.dslr.capture();
  const auto t1 = std::chrono::steady_clock::now();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  std::cout << "one capture: " << std::chrono::duration<double, std::milli>(t1 - t0).count()
            << " ms (684 x 456 px, one flat leaf)\n";
  const core::Image8& img = shot->rgb;
  const DslrIntrinsics K = SimDslrCamera{}.intrinsics();
  ASSERT_EQ(img.width, K.width);
  ASSERT_EQ(img.height, K.height);

  const Eigen::Vector2d c = project(rig.pose, kCentre);
  EXPECT_TRUE(
      leafGreen(img, static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y()))));
  // 35 mm across from the midrib: 15 mm beyond the leaf's edge, the cloth (grey, dark).
  const Eigen::Vector2d off = project(rig.pose, kCentre + Eigen::Vector3d(0, 0.035, 0));
  const int ox = static_cast<int>(std::lround(off.x())),
            oy = static_cast<int>(std::lround(off.y()));
  EXPECT_FALSE(leafGreen(img, ox, oy));
  EXPECT_LT(img.at(ox, oy, 1), 90);

  // The segmented leaf lies along image x, centred across on the projected midrib.
  auto seg = core::segmentLeafImage(img);
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  EXPECT_NEAR(seg->centroid_y, c.y(), 2.0);
  EXPECT_LT(std::abs(seg->axis_angle_rad), 0.02);

  // Truth: the leaf the axis meets, where, at what depth (the plane is 200 mm below the lens).
  ASSERT_TRUE(shot->metadata.truth);
  const DslrSimTruth& truth = *shot->metadata.truth;
  EXPECT_EQ(truth.leaf_index, std::optional<int>(1));
  EXPECT_FALSE(truth.infected);
  ASSERT_TRUE(truth.axis_depth_m && truth.axis_along_from_centre_m && truth.axis_across_m);
  EXPECT_NEAR(*truth.axis_depth_m, 0.2, 1e-5);  // float mesh
  EXPECT_NEAR(*truth.axis_along_from_centre_m, 0.030, 1e-5);
  EXPECT_NEAR(*truth.axis_across_m, 0.010, 1e-5);  // +y is the blade's +across side
  // The leaf crosses the whole 684 px frame 190 px wide (fx 950 px * 40 mm / 200 mm).
  EXPECT_NEAR(truth.leaf_pixel_share, 190.0 / K.height, 0.01);
}

TEST(SimPlantDslr, TextureWindowsFindTheLeaf) {
  // What the diagnosis needs: the leaf segmented and the texture windows on it.
  Rig rig(flatLeafPlant(true, 0.7));
  rig.pose = above(kCentre, 0.2);
  auto shot = rig.dslr.capture();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  auto seg = core::segmentLeafImage(shot->rgb);
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  auto windows = core::extractTextureWindows(shot->rgb, *seg);
  ASSERT_TRUE(windows.ok()) << windows.error().message;
  // The 190 px wide leaf spans the frame: all five 96 px windows along it fit on it.
  EXPECT_EQ(windows->size(), 5u);
}

TEST(SimPlantDslr, CloserMakesTheLeafLargerByTheRatioOfDistances) {
  Rig rig(flatLeafPlant(false, 0));
  const DslrIntrinsics K = SimDslrCamera{}.intrinsics();
  int width_px[2];
  const double heights[2] = {0.2, 0.1};
  for (int k = 0; k < 2; ++k) {
    rig.pose = above(kCentre, heights[k]);
    auto shot = rig.dslr.capture();
    ASSERT_TRUE(shot.ok()) << shot.error().message;
    auto seg = core::segmentLeafImage(shot->rgb);
    ASSERT_TRUE(seg.ok()) << seg.error().message;
    width_px[k] = maskRowsInColumn(seg->mask, K.width / 2);
    // Pinhole: fx * width / distance (190 and 380 px); +-3 px for the edge pixels, the
    // in-focus blur (0.5 px) and the mask's opening and closing.
    EXPECT_NEAR(width_px[k], K.fx * kWidthM / heights[k], 3.0) << heights[k] << " m";
  }
  EXPECT_NEAR(static_cast<double>(width_px[1]) / width_px[0], 0.2 / 0.1, 0.04);
}

TEST(SimPlantDslr, TiltedViewForeshortensTheApparentWidth) {
  Rig rig(flatLeafPlant(false, 0));
  const DslrIntrinsics K = SimDslrCamera{}.intrinsics();
  // 200 mm from the centre, the view tilted 50 deg from the normal about the midrib (towards
  // +y): image x still along the leaf, the width foreshortened by about cos 50 deg.
  const double tilt = 50.0 * M_PI / 180.0;
  const Eigen::Vector3d eye = kCentre + 0.2 * Eigen::Vector3d(0, std::sin(tilt), std::cos(tilt));
  rig.pose = lookAt(eye, kCentre, Eigen::Vector3d::UnitX());
  auto shot = rig.dslr.capture();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  auto seg = core::segmentLeafImage(shot->rgb);
  ASSERT_TRUE(seg.ok()) << seg.error().message;
  // Expected: the distance between the two projected edges (exact perspective, the near
  // edge a little larger than the far one), 122 px; +-3 px as above.
  const double expected = (project(rig.pose, kCentre + Eigen::Vector3d(0, kWidthM / 2, 0)) -
                           project(rig.pose, kCentre - Eigen::Vector3d(0, kWidthM / 2, 0)))
                              .norm();
  EXPECT_NEAR(expected, K.fx * kWidthM * std::cos(tilt) / 0.2, 2.0);  // about cos 50 deg
  EXPECT_NEAR(maskRowsInColumn(seg->mask, K.width / 2), expected, 3.0);
  ASSERT_TRUE(shot->metadata.truth->axis_depth_m);
  EXPECT_NEAR(*shot->metadata.truth->axis_depth_m, 0.2, 1e-5);
}

/// Share of leaf pixels between `inner_px` and `outer_px` rows from the midrib row (off the
/// pale midrib and the edge, where the leaf blends into the grey cloth) whose red-to-green
/// ratio exceeds what healthy tissue shows. Linear ratio 0.6 is sRGB (0.6)^(1/2.2) = 0.79:
/// healthy tissue is at most 0.14 / 0.30 (linear) = 0.71 in sRGB, 4 noise sd below; the
/// chlorotic streaks' cores at severity >= 0.8 are at least 0.73 linear (sim_leaf_texture's
/// colours).
double chloroticShare(const core::Image8& img, const core::Image8& mask, double midrib_row,
                      double inner_px, double outer_px) {
  long leaf = 0, pale = 0;
  for (int y = 0; y < img.height; ++y) {
    if (std::abs(y - midrib_row) < inner_px || std::abs(y - midrib_row) > outer_px) continue;
    for (int x = 0; x < img.width; ++x) {
      if (mask.at(x, y) == 0) continue;
      ++leaf;
      pale += img.at(x, y, 0) > 0.79 * img.at(x, y, 1);
    }
  }
  return leaf > 0 ? static_cast<double>(pale) / leaf : 0.0;
}

TEST(SimPlantDslr, InfectedLeavesShowChloroticStreaksHealthyOnesDoNot) {
  double share[2];
  for (int infected = 0; infected < 2; ++infected) {
    // Severity 1 per plant: x0.8..1.2 per leaf, so at least 0.8.
    Rig rig(flatLeafPlant(infected == 1, 1.0));
    rig.pose = above(kCentre, 0.2);
    auto shot = rig.dslr.capture();
    ASSERT_TRUE(shot.ok()) << shot.error().message;
    EXPECT_EQ(shot->metadata.truth->infected, infected == 1);
    auto seg = core::segmentLeafImage(shot->rgb);
    ASSERT_TRUE(seg.ok()) << seg.error().message;
    // The midrib (at most 3 mm wide, its paling Gaussian of sd <= 1.5 mm) stays out: a band
    // of +-4.5 mm, 21 px at 200 mm; so do the 5 px inside each edge (95 px from the midrib).
    share[infected] =
        chloroticShare(shot->rgb, seg->mask, project(rig.pose, kCentre).y(), 21.5, 90);
  }
  // Streaks cover 6 % + 39 % x severity of the blade (>= 37 %), their pale cores well over
  // a quarter of that; healthy tissue never passes the ratio.
  EXPECT_LT(share[0], 0.01);
  EXPECT_GT(share[1], 0.10);
  std::cout << "chlorotic share: healthy " << share[0] << ", infected " << share[1] << "\n";
}

TEST(SimPlantDslr, NearerLeafHidesTheOneBehindAndIsTheOneReported) {
  // A second flat leaf 50 mm above the first, crossing it at right angles (along +y).
  sim::MaizePlant plant = flatLeafPlant(false, 0);
  sim::LeafBladeShape s;
  s.base_base = kCentre + Eigen::Vector3d(0, -0.15, 0.05);
  s.length_m = 0.30;
  s.max_width_m = kWidthM;
  s.base_width_fraction = 1.0;
  s.widest_at = 0.9;
  s.azimuth_rad = M_PI / 2;
  s.insertion_elevation_rad = 0;
  s.droop_rad = 0;
  s.fold_rad = 0;
  const sim::LeafBlade top = sim::buildLeafBlade(s, core::leafLabel(2));
  plant.mesh.append(top.mesh);
  core::LeafTruth t = plant.truth.leaves.front();
  t.index = 2;
  t.midrib_base = top.midrib_base;
  t.base_base = top.midrib_base.front();
  t.tip_base = top.midrib_base.back();
  t.center_base = kCentre + Eigen::Vector3d(0, 0, 0.05);
  plant.truth.leaves.push_back(t);
  plant.truth.leaf_count = 2;

  Rig rig(plant);
  rig.pose = above(kCentre, 0.2);
  auto shot = rig.dslr.capture();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  ASSERT_TRUE(shot->metadata.truth->axis_depth_m);
  EXPECT_EQ(shot->metadata.truth->leaf_index, std::optional<int>(2));
  EXPECT_NEAR(*shot->metadata.truth->axis_depth_m, 0.15, 1e-5);
  // The lower leaf still shows beside the upper one: 50 mm along +x from the centre is
  // outside the upper leaf's 40 mm.
  const Eigen::Vector2d side = project(rig.pose, kCentre + Eigen::Vector3d(0.05, 0, 0));
  EXPECT_TRUE(leafGreen(shot->rgb, static_cast<int>(std::lround(side.x())),
                        static_cast<int>(std::lround(side.y()))));
}

TEST(SimPlantDslr, LookingPastThePlantIsADeviceErrorSayingHowFarOff) {
  Rig rig(flatLeafPlant(true, 0.7));
  // 150 mm beside the leaf centre, across it: the leaf's near edge is 130 mm off the axis,
  // outside the 144 x 96 mm field of view at 200 mm, which reaches 48 mm across the leaf.
  rig.pose = above(kCentre + Eigen::Vector3d(0, 0.15, 0), 0.2);
  auto shot = rig.dslr.capture();
  ASSERT_FALSE(shot.ok());
  EXPECT_EQ(shot.error().code, core::ErrorCode::Device);
  EXPECT_NE(shot.error().message.find("no leaf"), std::string::npos) << shot.error().message;
  EXPECT_NE(shot.error().message.find("150 mm"), std::string::npos) << shot.error().message;
}

TEST(SimPlantDslr, PoseErrorsArePassedOn) {
  SimPlantDslr dslr(flatLeafPlant(false, 0), [] {
    return core::Result<core::Pose>(core::makeError(core::ErrorCode::Timeout, "arm silent"));
  });
  auto shot = dslr.capture();
  ASSERT_FALSE(shot.ok());
  EXPECT_EQ(shot.error().code, core::ErrorCode::Timeout);
}

TEST(SimPlantDslr, NewShotsOfALeafChangeLightAndNoiseNotTheLeaf) {
  Rig rig(flatLeafPlant(true, 0.5), SimPlantDslrOptions{});
  rig.pose = above(kCentre, 0.2) * core::thesisFlangeDslr().inverse();
  auto first = rig.dslr.capture();
  auto second = rig.dslr.capture();
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->metadata.sequence, 0u);
  EXPECT_EQ(second->metadata.sequence, 1u);
  EXPECT_NE(first->rgb.pixels, second->rgb.pixels);
  EXPECT_EQ(first->metadata.truth->severity, second->metadata.truth->severity);
  // Default mounting: the thesis's; the flange pose above puts the camera where `above` says.
  ASSERT_TRUE(first->metadata.truth->axis_depth_m);
  EXPECT_NEAR(*first->metadata.truth->axis_depth_m, 0.2, 1e-5);
}

TEST(SimPlantDslr, LeafAppearanceIsSeededPerLeaf) {
  core::PlantTruth plant = flatLeafPlant(true, 0.5).truth;
  const SimLeafAppearance a = SimPlantDslr::leafAppearance(plant, 1, 7);
  const SimLeafAppearance again = SimPlantDslr::leafAppearance(plant, 1, 7);
  const SimLeafAppearance other = SimPlantDslr::leafAppearance(plant, 2, 7);
  EXPECT_EQ(a.seed, again.seed);
  EXPECT_EQ(a.severity, again.severity);
  EXPECT_NE(a.seed, other.seed);
  EXPECT_EQ(a.extent, 1.0);
  // Per-leaf variation of the plant's severity: x0.8..1.2.
  EXPECT_GE(a.severity, 0.5 * 0.8 - 1e-12);
  EXPECT_LE(a.severity, 0.5 * 1.2 + 1e-12);
  // Infection unknown counts as healthy.
  plant.infected.reset();
  EXPECT_FALSE(SimPlantDslr::leafAppearance(plant, 1, 7).infected);
}

}  // namespace
}  // namespace phenoarm::devices
