// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// Measured traits of one leaf, base frame, metres and radians inside the program.
/// A trait that could not be measured is empty (written as null), with the reason in the
/// plant's warnings.
struct LeafTraits {
  int index = 0;  ///< 1-based, bottom to top by the height of the leaf base
  std::optional<double> length_m;
  std::optional<double> width_m;
  std::optional<double> area_m2;          ///< one-sided
  std::optional<double> inclination_rad;  ///< base-to-tip chord above the horizontal
  std::optional<double> azimuth_rad;      ///< base-to-tip chord direction, atan2(y, x) in base
  std::size_t points = 0;                 ///< cloud points assigned to the leaf
  bool whorl = false;  ///< an unfolding top leaf (rolled, upright), not a collared leaf
  Eigen::Vector3d base_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d center_base = Eigen::Vector3d::Zero();  ///< skeleton midpoint by arc length
  std::optional<Eigen::Vector3d> center_normal_base;      ///< unit surface normal at the centre
  std::vector<Eigen::Vector3d> skeleton_base;             ///< midrib polyline, base to tip
};

/// Measured traits of a plant.
struct PlantTraits {
  int leaf_count = 0;
  std::optional<double> stem_height_m;    ///< soil surface to the top collar
  std::optional<double> plant_height_m;   ///< soil surface to the highest plant point
  std::optional<double> stem_diameter_m;  ///< the method used is named in the parameters
  std::optional<double> stem_diameter_cylinder_m;    ///< circle fit across the stem points
  std::optional<double> stem_diameter_silhouette_m;  ///< projected stem area / visible length
  double soil_height_m = 0;               ///< z of the soil surface in base (height zero)
  std::vector<LeafTraits> leaves;
  std::vector<std::string> warnings;  ///< why a trait is null, and anything the user should know
};

}  // namespace phenoarm::core
