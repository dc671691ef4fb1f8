// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_leaf_centre_shots.h"

#include <gtest/gtest.h>

#include "devices/acquisition/leaf_target_frame.h"
#include "devices/sim/maize_plant.h"

namespace phenoarm::devices {
namespace {

sim::MaizePlant plantOfSeed(std::uint64_t seed) {
  sim::MaizePlantParams p;
  p.stage = sim::growthStageForSeed(seed);
  return sim::generateMaizePlant(p, seed);
}

// The camera sits on the true normal at the leaf centre, 200 mm out, looking back at it.
TEST(SimLeafCentreShots, PoseFacesTheTrueLeafCentreAlongItsNormal) {
  const sim::MaizePlant plant = plantOfSeed(3);
  auto surface = buildSimPlantSurface(plant);
  ASSERT_TRUE(surface.ok()) << surface.error().message;
  const core::LeafTruth& leaf = plant.truth.leaves[plant.truth.leaves.size() - 2];
  auto T = simDslrPoseAtTrueLeafCentre(*surface, leaf.index);
  ASSERT_TRUE(T.ok()) << T.error().message;
  const Eigen::Vector3d centre = polylineMidpoint(leaf.midrib_base);
  const Eigen::Vector3d to_camera = T->translation() - centre;
  EXPECT_NEAR(to_camera.norm(), 0.20, 1e-9);
  // The optical axis (camera z) points from the camera at the centre: image centre = leaf centre.
  EXPECT_NEAR(T->linear().col(2).dot(-to_camera.normalized()), 1.0, 1e-9);
  // The normal chosen is the upper side's, and the frame is a rotation.
  EXPECT_GE(to_camera.z(), 0.0);
  EXPECT_NEAR(T->linear().determinant(), 1.0, 1e-9);
  EXPECT_FALSE(simDslrPoseAtTrueLeafCentre(*surface, 99).ok());
}

// The shots are of the aimed leaves, top first, with the plant's infection; the second
// leaf from the top of this plant is not hidden by the whorl leaf above it, so the camera's
// truth has it in view (the optical axis meets it).
TEST(SimLeafCentreShots, ShotsShowTheAimedLeafWithThePlantsInfection) {
  auto shots = simulatePlantLeafShots(3, true, 0.8, 7, 2, 2);
  ASSERT_TRUE(shots.ok()) << shots.error().message;
  ASSERT_EQ(shots->size(), 4u);  // 2 leaves x 2 days
  const sim::MaizePlant plant = plantOfSeed(3);
  for (const SimPlantLeafShot& s : *shots) {
    EXPECT_EQ(s.leaf_index, plant.truth.leaf_count + 1 - s.leaf);
    EXPECT_GT(s.severity, 0.8 * 0.8 - 1e-9);  // the plant's severity x0.8..1.2 per leaf
    EXPECT_LT(s.severity, 0.8 * 1.2 + 1e-9);
    EXPECT_EQ(s.rgb.channels, 3);
    if (s.leaf == 2) {
      EXPECT_EQ(s.leaf_in_view, s.leaf_index);
    }
  }
  // Two days of one leaf: the same scene, new lighting and noise.
  EXPECT_NE((*shots)[0].rgb.pixels, (*shots)[1].rgb.pixels);
  auto too_many = simulatePlantLeafShots(2, false, 0, 7, 99, 1);
  ASSERT_FALSE(too_many.ok());
  EXPECT_NE(too_many.error().message.find("fewer leaves"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::devices
