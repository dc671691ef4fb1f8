// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/plant_infection.h"

#include "devices/sim/seeded_random.h"

namespace phenoarm::devices::sim {

namespace {
/// Separates the infection's stream from the plant geometry's (seeded with `seed` itself).
constexpr std::uint64_t kInfectionStream = 0x5C3D1A7E0B1F2A93ull;
}  // namespace

PlantInfection simulatedInfection(std::uint64_t seed) {
  SeededRandom rng(seed ^ kInfectionStream);
  PlantInfection out;
  out.infected = rng.uniform(0.0, 1.0) < 0.5;
  const double severity = rng.uniform(0.3, 1.0);  // drawn either way: one stream per seed
  out.severity = out.infected ? severity : 0.0;
  return out;
}

}  // namespace phenoarm::devices::sim
