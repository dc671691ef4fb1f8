// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace phenoarm::core {

/// Ground truth of one leaf (truth/truth.json), base frame, metres inside the program.
struct LeafTruth {
  int index = 0;  ///< 1-based, bottom to top by the height of the leaf base
  double length_m = 0;
  double width_m = 0;
  double area_m2 = 0;          ///< one-sided
  double inclination_rad = 0;  ///< angle of the base-to-tip chord above the horizontal
  double azimuth_rad = 0;  ///< direction of the base-to-tip chord in the base xy plane, atan2(y, x)
  Eigen::Vector3d base_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d center_base = Eigen::Vector3d::Zero();  ///< midrib midpoint by arc length
  std::vector<Eigen::Vector3d> midrib_base;               ///< polyline base to tip (extra key)
};

/// Ground truth of a plant.
struct PlantTruth {
  std::string source = "simulation";
  int leaf_count = 0;
  double stem_height_m = 0;   ///< soil surface to the top collar
  double plant_height_m = 0;  ///< soil surface to the highest point of the plant
  double stem_diameter_m = 0;
  std::optional<bool> infected;
  /// 0..1, how strong the simulated mosaic symptoms are (extra key "infection_severity" of
  /// "plant", written when set): what the simulated DSLR renders on an infected plant's leaves.
  std::optional<double> infection_severity;
  /// The seed sim::generateMaizePlant made the plant from (extra key "simulation_seed",
  /// written when set): the simulated DSLR draws the same plant's meshes again from it.
  std::optional<std::uint64_t> simulation_seed;
  std::vector<LeafTruth> leaves;
};

/// truth.json text ("phenoarm.truth/1"); lengths written in mm as the spec names them,
/// plus "midrib_base" polylines in metres.
std::string serializeTruth(const PlantTruth& truth);

/// Parses truth.json; `origin` names the file in error messages. Every field of the spec is
/// required except "source", "plant.infected" (absent or null: unknown) and "midrib_base".
/// Fails with InvalidInput naming the JSON path and problem (malformed JSON, missing field,
/// wrong type), or Unsupported for a schema version newer than 1. Unknown keys are ignored.
Result<PlantTruth> parseTruth(const std::string& text, const std::string& origin);

/// Reads `<session>/truth/truth.json`; NotFound when it is absent, else as parseTruth.
Result<PlantTruth> readTruth(const std::filesystem::path& session_dir);

/// Writes `<session>/truth/truth.json` atomically (temporary file, then rename), creating
/// `truth/` when missing; fails with Io naming the file.
Status writeTruth(const std::filesystem::path& session_dir, const PlantTruth& truth);

}  // namespace phenoarm::core
