// SPDX-License-Identifier: GPL-3.0-or-later
// The diagnosis on what SimPlantDslr shows of generated plants from a pose facing each leaf
// centre: trained on such images of some plants, it tells held-out plants apart.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <iostream>
#include <vector>

#include "core/diagnosis.h"
#include "devices/dslr/sim_plant_dslr.h"
#include "devices/sim/plant_infection.h"

namespace phenoarm::devices {
namespace {

/// Seeds from `from` on whose plant is (not) infected; infected with severity >= 0.5 (mild
/// cases are bench-diagnosis's subject), `count` of them.
std::vector<std::uint64_t> seeds(bool infected, int count, std::uint64_t from = 1) {
  std::vector<std::uint64_t> out;
  for (std::uint64_t s = from; static_cast<int>(out.size()) < count; ++s) {
    const auto inf = sim::simulatedInfection(s);
    if (inf.infected == infected && (!infected || inf.severity >= 0.5)) out.push_back(s);
  }
  return out;
}

/// The camera 200 mm out along leaf `index`'s surface normal at its centre (the upper side),
/// looking at the centre, image x along the midrib: what leaf imaging aims for.
core::Pose facingLeafCentre(const SimPlantSurface& s, int index) {
  const core::LeafTruth& leaf = s.truth.leaves[index - 1];
  const std::size_t mid = (leaf.midrib_base.size() - 1) / 2;
  const Eigen::Vector3d centre = leaf.midrib_base[mid];
  std::size_t nearest = 0;
  for (std::size_t v = 0; v < s.mesh.vertices.size(); ++v)
    if ((s.mesh.vertices[v].cast<double>() - centre).norm() <
        (s.mesh.vertices[nearest].cast<double>() - centre).norm())
      nearest = v;
  Eigen::Vector3d n = s.normals[nearest].cast<double>();
  if (n.z() < 0) n = -n;
  const Eigen::Vector3d z = -n;
  const Eigen::Vector3d along = leaf.midrib_base[mid + 1] - leaf.midrib_base[mid];
  const Eigen::Vector3d x = (along - along.dot(z) * z).normalized();
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = centre + 0.2 * n;
  return T;
}

/// Images of the two top collared leaves of the V4 plant of `seed` (what leaf imaging takes),
/// each from facingLeafCentre, that the camera sees unhidden (the optical axis meets that leaf
/// first: the upright whorl leaf can stand in the way). Lower leaves are left out: seen under
/// the upper ones, the segmentation's largest green component is often an upper leaf out of
/// focus, whose blurred texture looks healthy.
std::vector<core::Image8> leafImages(std::uint64_t seed) {
  sim::MaizePlantParams params;
  params.stage = sim::GrowthStage::V4;
  const sim::MaizePlant plant = sim::generateMaizePlant(params, seed);
  auto surface = buildSimPlantSurface(plant);
  EXPECT_TRUE(surface.ok()) << surface.error().message;
  core::Pose pose = core::Pose::Identity();
  SimPlantDslrOptions o;
  o.T_flange_dslr = core::Pose::Identity();
  o.seed = seed;
  SimPlantDslr dslr(
      plant, [&] { return core::Result<core::Pose>(pose); }, o);
  std::vector<core::Image8> out;
  for (int index : {plant.truth.leaf_count - 1, plant.truth.leaf_count - 2}) {
    pose = facingLeafCentre(*surface, index);
    auto shot = dslr.capture();
    if (shot.ok() && shot->metadata.truth->leaf_index == std::optional<int>(index))
      out.push_back(std::move(shot->rgb));
  }
  return out;
}

// Six plants per class: with four, the whole-leaf colour features' spread over the few healthy
// training leaves was too narrow, and one held-out healthy leaf (seed 13) was called infected.
TEST(SimPlantDslrDiagnosis, TrainedOnSomePlantsItTellsHeldOutInfectedAndHealthyPlantsApart) {
  const core::DiagnosisParams params;
  core::TrainingSet set;
  set.classes = {"healthy", "infected"};
  for (const bool infected : {false, true})
    for (std::uint64_t seed : seeds(infected, 6))
      for (const core::Image8& img : leafImages(seed))
        core::addTrainingImage(set, img, infected ? 1 : 0, "seed " + std::to_string(seed), params);
  auto model = core::trainDiagnosis(set, params);
  ASSERT_TRUE(model.ok()) << model.error().message;

  for (const bool infected : {false, true}) {
    const std::vector<std::uint64_t> train = seeds(infected, 6);
    for (std::uint64_t seed : seeds(infected, 2, train.back() + 1)) {
      const std::vector<core::Image8> images = leafImages(seed);
      EXPECT_FALSE(images.empty()) << "seed " << seed << ": no leaf seen unhidden";
      for (std::size_t i = 0; i < images.size(); ++i) {
        auto d = core::diagnoseLeaf(*model, images[i]);
        ASSERT_TRUE(d.ok()) << d.error().message;
        std::cout << "seed " << seed << " (infected " << infected << ") image " << i
                  << ": p = " << d->p_positive << "\n";
        EXPECT_EQ(d->positive, infected) << "seed " << seed << " image " << i;
      }
    }
  }
}

}  // namespace
}  // namespace phenoarm::devices
