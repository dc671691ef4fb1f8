// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_dslr.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "devices/acquisition/dslr_leaf_pose.h"

namespace phenoarm::devices {
namespace {

/// Two leaves 100 mm apart, level, of a plant with the given infection.
core::PlantTruth twoLeafPlant(bool infected, double severity) {
  core::PlantTruth t;
  t.leaf_count = 2;
  t.infected = infected;
  t.infection_severity = severity;
  for (int k = 1; k <= 2; ++k) {
    core::LeafTruth l;
    l.index = k;
    l.center_base = Eigen::Vector3d(0.6, -0.05 + 0.1 * (k - 1), 0.1);
    t.leaves.push_back(l);
  }
  return t;
}

/// The flange pose that puts the thesis-mounted DSLR `standoff` above `centre`, looking down.
core::Pose flangeAbove(const Eigen::Vector3d& centre, double standoff) {
  LeafTargetFrame leaf;
  leaf.T_base_leaf.translation() = centre;  // identity rotation: normal +z
  return dslrPoseAtLeaf(leaf, standoff) * core::thesisFlangeDslr().inverse();
}

TEST(SimPlantDslr, ShowsTheLeafItIsAimedAtWithThePlantsInfection) {
  const core::PlantTruth plant = twoLeafPlant(true, 0.7);
  core::Pose flange = flangeAbove(plant.leaves[1].center_base, 0.2);
  SimPlantDslr dslr(plant, [&] { return core::Result<core::Pose>(flange); });
  auto shot = dslr.capture();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  ASSERT_TRUE(shot->metadata.truth);
  EXPECT_EQ(shot->metadata.truth->leaf_index, std::optional<int>(2));
  EXPECT_TRUE(shot->metadata.truth->infected);
  // Per-leaf variation of the plant's severity: x0.8..1.2.
  EXPECT_GE(shot->metadata.truth->severity, 0.7 * 0.8 - 1e-12);
  EXPECT_LE(shot->metadata.truth->severity, 0.7 * 1.2 + 1e-12);
  const DslrIntrinsics K = SimDslrCamera{}.intrinsics();
  EXPECT_EQ(shot->rgb.width, K.width);
  EXPECT_EQ(shot->rgb.height, K.height);

  // Aimed at the other leaf: that one.
  flange = flangeAbove(plant.leaves[0].center_base, 0.2);
  shot = dslr.capture();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  EXPECT_EQ(shot->metadata.truth->leaf_index, std::optional<int>(1));
  EXPECT_EQ(shot->metadata.sequence, 1u);
}

TEST(SimPlantDslr, HealthyPlantShowsNoSymptoms) {
  const core::PlantTruth plant = twoLeafPlant(false, 0.0);
  const core::Pose flange = flangeAbove(plant.leaves[0].center_base, 0.2);
  SimPlantDslr dslr(plant, [&] { return core::Result<core::Pose>(flange); });
  auto shot = dslr.capture();
  ASSERT_TRUE(shot.ok()) << shot.error().message;
  EXPECT_FALSE(shot->metadata.truth->infected);
  EXPECT_EQ(shot->metadata.truth->severity, 0.0);
}

TEST(SimPlantDslr, NoLeafCentreInTheImageIsADeviceErrorSayingHowFarOff) {
  const core::PlantTruth plant = twoLeafPlant(true, 0.7);
  // 150 mm beside the nearest leaf: outside the 144 x 96 mm field of view at 200 mm.
  const core::Pose flange =
      flangeAbove(plant.leaves[0].center_base + Eigen::Vector3d(0.15, 0, 0), 0.2);
  SimPlantDslr dslr(plant, [&] { return core::Result<core::Pose>(flange); });
  auto shot = dslr.capture();
  ASSERT_FALSE(shot.ok());
  EXPECT_EQ(shot.error().code, core::ErrorCode::Device);
  EXPECT_NE(shot.error().message.find("no leaf centre"), std::string::npos) << shot.error().message;
  EXPECT_NE(shot.error().message.find("150 mm"), std::string::npos) << shot.error().message;
}

TEST(SimPlantDslr, PoseErrorsArePassedOn) {
  SimPlantDslr dslr(twoLeafPlant(false, 0), [] {
    return core::Result<core::Pose>(core::makeError(core::ErrorCode::Timeout, "arm silent"));
  });
  auto shot = dslr.capture();
  ASSERT_FALSE(shot.ok());
  EXPECT_EQ(shot.error().code, core::ErrorCode::Timeout);
}

TEST(SimPlantDslr, LeafAppearanceIsSeededPerLeaf) {
  const core::PlantTruth plant = twoLeafPlant(true, 0.5);
  const SimLeafAppearance a = SimPlantDslr::leafAppearance(plant, 1, 7);
  const SimLeafAppearance again = SimPlantDslr::leafAppearance(plant, 1, 7);
  const SimLeafAppearance other = SimPlantDslr::leafAppearance(plant, 2, 7);
  EXPECT_EQ(a.seed, again.seed);
  EXPECT_EQ(a.severity, again.severity);
  EXPECT_NE(a.seed, other.seed);
  EXPECT_EQ(a.extent, 1.0);
  // Infection unknown counts as healthy.
  core::PlantTruth unknown = plant;
  unknown.infected.reset();
  EXPECT_FALSE(SimPlantDslr::leafAppearance(unknown, 1, 7).infected);
}

}  // namespace
}  // namespace phenoarm::devices
