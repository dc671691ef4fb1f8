// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// Shape of one maize leaf blade, all values chosen by the caller. Base frame, metres,
/// radians. t = s / length_m is the fraction of midrib arc length from the base.
///
/// Midrib: its tangent has elevation insertion_elevation_rad - droop_rad * t^droop_exponent
/// above the horizontal (so curvature grows towards the tip; floored at -80 deg) and
/// azimuth azimuth_rad + azimuth_drift_rad * t^2.
/// Width: rises from base_width_fraction * max_width_m at the collar to max_width_m at
/// t = widest_at (quarter sine), then falls to a point at the tip as
/// cos(pi/2 * ((t - widest_at) / (1 - widest_at))^tip_exponent).
/// Cross-section: each half leaves the midrib at fold_rad above the blade plane (a V)
/// and curls further, its total curl across the blade going from roll_base_rad at the
/// collar to roll_tip_rad at the tip (about 2 pi: rolled into a tube, as in the whorl),
/// plus an optional wavy margin. The blade twists about the midrib by twist_rad * t^1.3.
struct LeafBladeShape {
  Eigen::Vector3d base_base = Eigen::Vector3d::Zero();  ///< where the midrib leaves the stem
  double length_m = 0.1;                                ///< midrib arc length
  double max_width_m = 0.01;
  double base_width_fraction = 0.4;
  double widest_at = 0.55;
  double tip_exponent = 1.1;
  double azimuth_rad = 0;
  double azimuth_drift_rad = 0;
  double insertion_elevation_rad = 0.9;
  double droop_rad = 0.5;
  double droop_exponent = 2.0;
  double twist_rad = 0;
  double fold_rad = 0.1;
  double roll_base_rad = 0;
  double roll_tip_rad = 0;
  double wave_amplitude_m = 0;  ///< out-of-plane margin wave, peaks mid-blade
  double wave_length_m = 0.04;
  double wave_phase_rad = 0;
  float reflectivity = 0.6f;
};

/// Midrib sample spacing (at most; the length is split into equal steps).
constexpr double kMidribStepM = 0.002;
/// Mesh points across the blade at each midrib sample (odd: the middle one is the midrib).
constexpr int kPointsAcrossBlade = 9;

/// A triangulated blade and the exact midrib it was built on.
struct LeafBlade {
  Mesh mesh;
  /// Base to tip; every point is a mesh vertex (the middle point of a cross-section,
  /// the last one the tip). Its segments all have length length_m / (size() - 1).
  std::vector<Eigen::Vector3d> midrib_base;
  double max_width_m = 0;  ///< largest cross-section width (arc length across) sampled
};

/// The midrib polyline alone (as buildLeafBlade makes it), for cheap shape checks.
std::vector<Eigen::Vector3d> leafMidrib(const LeafBladeShape& shape);

/// Blade width at fraction t of the length (0 at t = 1).
double leafWidthAt(const LeafBladeShape& shape, double t);

/// Builds the blade: kPointsAcrossBlade points per midrib sample, a fan to the pointed
/// tip, every triangle with `label` and the shape's reflectivity.
LeafBlade buildLeafBlade(const LeafBladeShape& shape, std::uint32_t label);

}  // namespace phenoarm::devices::sim
