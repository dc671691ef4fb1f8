// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// Shape of a seedling stem (the pseudo-stem of nested leaf sheaths): a straight, tapered
/// tube of elliptic cross-section, closed by a cap at the top. Base frame, metres.
/// "Axial" positions are distances along `axis` from `base_base`.
struct StemShape {
  Eigen::Vector3d base_base = Eigen::Vector3d::Zero();   ///< axis point on the soil surface
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       ///< unit, upwards
  Eigen::Vector3d major_dir = Eigen::Vector3d::UnitX();  ///< unit, normal to axis
  double bottom_m = 0;      ///< axial start of the tube (negative: below the soil)
  double top_m = 0.1;       ///< axial end of the tube, where the cap is
  double radius_m = 0.004;  ///< mean radius at axial 0
  /// The mean radius falls linearly by this fraction of radius_m per `taper_length_m`.
  double taper = 0.25;
  double taper_length_m = 0.1;
  double ellipticity = 1.1;  ///< major / minor semi-axis, >= 1
  float reflectivity = 0.55f;
};

/// The axis point at an axial position.
Eigen::Vector3d stemAxisPoint(const StemShape& stem, double axial_m);

/// The surface point at an axial position and an angle from major_dir towards
/// axis x major_dir (parametric ellipse angle).
Eigen::Vector3d stemSurfacePoint(const StemShape& stem, double axial_m, double angle_rad);

/// Mean of the major and minor diameters at an axial position, metres.
double stemMeanDiameter(const StemShape& stem, double axial_m);

/// Triangulates the tube (rings about every 2 mm, 24 points around) and its top cap,
/// every triangle with `label` and the stem's reflectivity; the bottom stays open.
Mesh buildStemTube(const StemShape& stem, std::uint32_t label);

}  // namespace phenoarm::devices::sim
