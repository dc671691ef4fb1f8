// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The benchmarks' simulated plants: seed S gives growth stage V2 + S % 4, so consecutive
// seeds cycle through V2..V5, and a fixed creation time keeps the sessions reproducible.

#include <cstdint>
#include <filesystem>
#include <utility>

#include "core/progress.h"
#include "core/result.h"
#include "core/session.h"
#include "core/truth.h"
#include "devices/sim/session_simulator.h"

namespace phenoarm::bench {

struct SimulatedPlant {
  std::filesystem::path dir;  ///< the session folder (under the caller's temporary folder)
  core::LoadedSession session;
  core::PlantTruth truth;
};

/// Simulates the plant of `seed` with `params` (its stage is set from the seed) into a new
/// session under `out_root` and loads it back with its truth.
inline core::Result<SimulatedPlant> simulatePlant(devices::sim::SimulatedSessionParams params, std::uint64_t seed,
                                                  const std::filesystem::path& out_root) {
  params.plant.stage = static_cast<devices::sim::GrowthStage>(2 + seed % 4);
  core::NullProgress quiet;
  auto path = devices::sim::simulateSession(params, seed, out_root, "2026-12-14T10:00:00Z", quiet);
  if (!path) return path.error();
  auto session = core::loadSession(*path);
  if (!session) return session.error();
  auto truth = core::readTruth(*path);
  if (!truth) return truth.error();
  return SimulatedPlant{*path, std::move(*session), std::move(*truth)};
}

}  // namespace phenoarm::bench
