// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/plant_infection.h"

#include <gtest/gtest.h>

#include "devices/sim/maize_plant.h"

namespace phenoarm::devices::sim {
namespace {

TEST(PlantInfection, AboutHalfTheSeedsInfectedWithSeverityInRange) {
  int infected = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const PlantInfection a = simulatedInfection(seed);
    const PlantInfection b = simulatedInfection(seed);
    EXPECT_EQ(a.infected, b.infected);  // deterministic
    EXPECT_EQ(a.severity, b.severity);
    if (a.infected) {
      ++infected;
      EXPECT_GE(a.severity, 0.3);
      EXPECT_LT(a.severity, 1.0);
    } else {
      EXPECT_EQ(a.severity, 0.0);
    }
  }
  // Binomial(400, 0.5): mean 200, sd 10; 150..250 is five sd either way.
  EXPECT_GT(infected, 150);
  EXPECT_LT(infected, 250);
}

TEST(PlantInfection, GeneratedPlantCarriesItInItsTruth) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const MaizePlant plant = generateMaizePlant({}, seed);
    const PlantInfection want = simulatedInfection(seed);
    ASSERT_TRUE(plant.truth.infected);
    EXPECT_EQ(*plant.truth.infected, want.infected) << "seed " << seed;
    ASSERT_TRUE(plant.truth.infection_severity);
    EXPECT_EQ(*plant.truth.infection_severity, want.severity);
  }
}

}  // namespace
}  // namespace phenoarm::devices::sim
