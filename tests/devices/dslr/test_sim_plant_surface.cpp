// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/types.h"
#include "devices/sim/leaf_blade.h"

namespace phenoarm::devices {
namespace {

sim::MaizePlant plantOf(std::uint64_t seed, const Eigen::Vector3d& stem_base) {
  sim::MaizePlantParams p;
  p.stage = sim::GrowthStage::V4;
  p.stem_base_base = stem_base;
  return sim::generateMaizePlant(p, seed);
}

TEST(SimPlantSurface, MidribVerticesCarryTheirArcLengthAndEdgesHalfTheWidth) {
  const sim::MaizePlant plant = plantOf(5, {0.8, 0.0, -0.26});
  auto surface = buildSimPlantSurface(plant);
  ASSERT_TRUE(surface.ok()) << surface.error().message;
  ASSERT_EQ(surface->surface_mm.size(), plant.mesh.vertices.size());
  ASSERT_EQ(surface->normals.size(), plant.mesh.vertices.size());
  for (const core::LeafTruth& leaf : plant.truth.leaves) {
    SCOPED_TRACE(leaf.index);
    const double step_mm = leaf.length_m * 1e3 / (leaf.midrib_base.size() - 1);
    double widest = 0;
    int on_midrib = 0;
    for (std::size_t v = 0; v < plant.mesh.vertices.size(); ++v) {
      const Eigen::Vector3d p = plant.mesh.vertices[v].cast<double>();
      // Midrib point i is a vertex (leaf_blade.h): its arc length is i equal steps.
      for (std::size_t i = 0; i < leaf.midrib_base.size(); ++i) {
        if ((p - leaf.midrib_base[i]).norm() > 1e-6) continue;  // float vertices
        ++on_midrib;
        EXPECT_NEAR(surface->surface_mm[v].x(), i * step_mm, 1e-3);
        EXPECT_EQ(surface->surface_mm[v].y(), 0.0f);
      }
    }
    EXPECT_EQ(on_midrib, static_cast<int>(leaf.midrib_base.size()));
    for (std::size_t t = 0; t < plant.mesh.triangles.size(); ++t) {
      if (plant.mesh.labels[t] != core::leafLabel(leaf.index)) continue;
      for (int k = 0; k < 3; ++k)
        widest =
            std::max(widest, 2.0 * std::abs(surface->surface_mm[plant.mesh.triangles[t][k]].y()));
    }
    // The widest cross-section's chords against its arc, the truth's width: the margin wave
    // (up to a tenth of the width, normal to the blade) can flatten or deepen the V, so the
    // chords lie between the straight lateral extent, cos(fold <= 0.2 rad) = 0.98 of the arc,
    // and sqrt(1 + 0.2^2) = 1.02 of it; the rolled whorl leaf (no wave, no fold) loses at
    // most 1 - sin(x / 2) / (x / 2) = 0.7 % to chords of x = pi / 8.
    EXPECT_GE(widest, 0.975 * leaf.width_m * 1e3);
    EXPECT_LE(widest, 1.02 * leaf.width_m * 1e3);
  }
  for (const Eigen::Vector3f& n : surface->normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
}

TEST(SimPlantSurface, TruthOfAnotherPlantIsRefused) {
  sim::MaizePlant plant = plantOf(5, {0.8, 0.0, -0.26});
  for (auto& p : plant.truth.leaves[1].midrib_base) p.x() += 0.001;
  auto surface = buildSimPlantSurface(plant);
  ASSERT_FALSE(surface.ok());
  EXPECT_EQ(surface.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(surface.error().message.find("Leaf 2"), std::string::npos) << surface.error().message;
}

TEST(SimPlantSurface, RegeneratesThePlantOfATruthWhereverItStands) {
  // Not the generator's default stand: the truth's leaves tell where it stood.
  const sim::MaizePlant original = plantOf(5, {0.8, 0.0, -0.26});
  auto again = regenerateSimulatedPlant(original.truth, 5);
  ASSERT_TRUE(again.ok()) << again.error().message;
  ASSERT_EQ(again->mesh.vertices.size(), original.mesh.vertices.size());
  float worst = 0;
  for (std::size_t v = 0; v < original.mesh.vertices.size(); ++v)
    worst = std::max(worst, (again->mesh.vertices[v] - original.mesh.vertices[v]).norm());
  EXPECT_LT(worst, 1e-6f);  // float rounding of the shifted positions only

  auto other = regenerateSimulatedPlant(original.truth, 6);
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(other.error().message.find("seed 6"), std::string::npos) << other.error().message;

  core::PlantTruth two = original.truth;
  two.leaves.resize(2);
  two.leaf_count = 2;
  EXPECT_FALSE(regenerateSimulatedPlant(two, 5).ok());
}

TEST(SimPlantSurface, ASessionsPlantComesFromItsTruthSeedOrItsSimulatorId) {
  const sim::MaizePlant original = plantOf(5, {0.8, 0.0, -0.26});
  ASSERT_EQ(original.truth.simulation_seed, std::optional<std::uint64_t>(5)) << "the generator keeps it";
  // Any plant id: the truth names the seed (a GUI scan of queue plant DEMO-01).
  auto named = simulatedPlantOfSession(original.truth, "DEMO-01");
  ASSERT_TRUE(named.ok()) << named.error().message;
  EXPECT_EQ(named->mesh.vertices.size(), original.mesh.vertices.size());
  // A truth without the seed (recorded before it was kept): the SIM-<seed> id.
  core::PlantTruth old = original.truth;
  old.simulation_seed.reset();
  EXPECT_TRUE(simulatedPlantOfSession(old, "SIM-5").ok());
  auto unnamed = simulatedPlantOfSession(old, "DEMO-01");
  ASSERT_FALSE(unnamed.ok());
  EXPECT_EQ(unnamed.error().code, core::ErrorCode::InvalidInput);
  EXPECT_NE(unnamed.error().message.find("replay or gphoto2"), std::string::npos) << unnamed.error().message;
  // A wrong seed is refused, naming it.
  auto wrong = simulatedPlantOfSession(old, "SIM-6");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("SIM-6"), std::string::npos) << wrong.error().message;
}

TEST(SimPlantSurface, SeedFromTheSimulatorsPlantId) {
  EXPECT_EQ(seedOfSimulatedPlantId("SIM-42"), std::optional<std::uint64_t>(42));
  EXPECT_EQ(seedOfSimulatedPlantId("SIM-0"), std::optional<std::uint64_t>(0));
  EXPECT_FALSE(seedOfSimulatedPlantId("SIM-"));
  EXPECT_FALSE(seedOfSimulatedPlantId("SIM-4a"));
  EXPECT_FALSE(seedOfSimulatedPlantId("sim-4"));
  EXPECT_FALSE(seedOfSimulatedPlantId("P-17"));
  EXPECT_FALSE(seedOfSimulatedPlantId("SIM-12345678901234567890"));  // 20 digits
}

}  // namespace
}  // namespace phenoarm::devices
