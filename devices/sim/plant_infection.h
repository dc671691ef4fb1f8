// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

namespace phenoarm::devices::sim {

/// Whether a simulated plant carries sugarcane mosaic virus, and how strongly it shows.
struct PlantInfection {
  bool infected = false;
  double severity = 0;  ///< 0..1 (SimLeafAppearance::severity of its leaves); 0 when healthy
};

/// The infection of simulated plant `seed`: half the seeds infected, drawn from a random
/// stream of their own so the plant's shape does not change with it. Severity is drawn in
/// 0.3..1: the renderer's mild cases (< 0.2) are the ones the thesis's method misses, and a
/// plant-level check needs symptoms it can see (simulate-leaves covers the mild ones).
PlantInfection simulatedInfection(std::uint64_t seed);

}  // namespace phenoarm::devices::sim
