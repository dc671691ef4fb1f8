// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/result.h"
#include "core/truth.h"
#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// Growth stage: number of collared leaves (V2..V5), plus an unfolding whorl leaf.
enum class GrowthStage { V2 = 2, V3 = 3, V4 = 4, V5 = 5 };

/// Parses "V2".."V5" (case-insensitive).
core::Result<GrowthStage> parseGrowthStage(const std::string& text);

/// The stage the simulator gives plant `seed` when none is asked for: V2..V5 in turn.
inline GrowthStage growthStageForSeed(std::uint64_t seed) {
  return static_cast<GrowthStage>(2 + seed % 4);
}

/// What to generate. Ranges are drawn from the seed; defaults are realistic for V2..V5.
struct MaizePlantParams {
  GrowthStage stage = GrowthStage::V4;
  /// Where the plant stands: the stem base on the soil surface, base frame, metres.
  Eigen::Vector3d stem_base_base{0.80, 0.0, 0.14};
  /// Tilt of the stem from vertical, radians (drawn up to this bound).
  double max_stem_tilt_rad = 0.10;
};

/// A generated plant: its mesh (labels: stem and leaf k, bottom to top) and exact truth.
struct MaizePlant {
  Mesh mesh;
  core::PlantTruth truth;
};

/// Generates a seeded, deterministic maize seedling: same params and seed, same mesh (and
/// the same bytes with any standard library: see seeded_random.h).
///
/// The plant has `stage` collared leaves plus one rolled, upright whorl leaf, which is
/// the top leaf (index stage + 1) in the truth. Truth, base frame, metres, heights from
/// the soil surface at stem_base_base.z():
/// - stem_height_m: to the base of the highest collared leaf (the top collar), not the whorl;
/// - plant_height_m: to the highest mesh vertex (leaf arcs, whorl tip);
/// - stem_diameter_m: at mid-height between soil and top collar, mean of the elliptic
///   cross-section's major and minor diameters;
/// - leaf length_m: arc length of midrib_base (the polyline the blade mesh is built on,
///   every point a mesh vertex); width_m: largest blade width measured across the blade
///   surface, i.e. flattened (the rolled whorl leaf looks narrower than this);
///   area_m2: sum of the leaf's triangle areas (one side); inclination and azimuth of the
///   base-to-tip chord; center_base: midrib midpoint by arc length.
/// - infected, infection_severity: simulatedInfection(seed) (what the simulated DSLR shows).
/// Labels: core::kLabelStem for the stem tube, core::leafLabel(k) for leaf k. About 4k
/// (V2) to 18k (V5) triangles, a few milliseconds.
MaizePlant generateMaizePlant(const MaizePlantParams& params, std::uint64_t seed);

}  // namespace phenoarm::devices::sim
