// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/session.h"
#include "core/view_merge.h"

namespace phenoarm::core {

/// How cropToWorkspace finds and removes the table, the pot, the soil and the wall.
/// Lengths in metres, base frame (+z up).
struct CropParams {
  /// Soil, pot, stem and walls are fitted to points of at least this confidence only, so
  /// mixed pixels (beyond the rim, between a leaf and the wall) cannot bend the fits; every
  /// point is then classified by the fitted models. All points are used when fewer than a
  /// third pass (no confidence from the sensor).
  float fit_min_confidence = 0.5f;
  /// Points below table_height_m + this are the table.
  double table_margin_m = 0.010;
  /// The soil is searched from the bottom of the crop box up to this height above it.
  double soil_search_height_m = 0.15;
  /// Bin of the height histogram whose densest bin is the soil; wider than the soil's
  /// range noise (about 3 mm at 0.8 m) would blur the rim into it.
  double soil_bin_m = 0.004;
  /// Fewer points than this in the densest bin: no soil found.
  std::size_t soil_min_points = 30;
  /// Half height of the slab around the first guess whose points are fitted as the soil
  /// plane (about 3 sigma of the range noise).
  double soil_fit_band_m = 0.008;
  /// Largest plausible pot radius; wider rings around the soil are not the pot.
  double max_pot_radius_m = 0.25;
  /// The pot rim is searched up to this height above the soil.
  double rim_search_height_m = 0.04;
  /// Added to the pot radius found: the pot's own noise and its silhouette's mixed pixels.
  double pot_radius_margin_m = 0.012;
  /// Inside the pot's cylinder, points lower than max(rim, soil) + this are pot or soil.
  double pot_top_margin_m = 0.012;
  /// Within this radius of the stem axis (as found just above the rim) only points lower
  /// than soil + stem_soil_margin_m are removed, so the stem and the lowest leaf bases keep
  /// what stands above the soil's noise: 6 mm is 2 sigma of the soil's range noise at 0.8 m,
  /// which lets ~2 % of the few soil points there through (the outlier filters take most).
  /// In tuning on 8 simulated plants a 15 mm radius lost 2.9 % of the plant's surface points
  /// and an 8 mm margin 2.6 %, against 2.2 % with these values.
  double stem_keep_radius_m = 0.030;
  double stem_soil_margin_m = 0.006;
  /// Points lower than soil + this (3 sigma of its noise) are soil, anywhere in the pot's
  /// cylinder; it is also the whole cut when no rim is found.
  double soil_margin_m = 0.010;
  /// A vertical plane with at least this many points is a wall ...
  std::size_t wall_min_points = 100;
  /// ... when it is at least this far from the pot axis (so a hanging leaf is never a wall)
  double wall_min_distance_m = 0.15;
  /// ... and spans at least this much height.
  double wall_min_height_m = 0.10;
  /// Points within this distance of a wall (at least 3.5 sigma of the wall's own noise, as
  /// measured), or behind it, are removed.
  double wall_margin_m = 0.015;
  /// RANSAC inlier distance of the wall plane (noise at ~1.4 m is about 7 mm).
  double wall_inlier_m = 0.015;
  int wall_ransac_iterations = 300;
  int max_walls = 2;  ///< e.g. two walls in a corner
};

/// What cropToWorkspace found and removed.
struct CropResult {
  MergedCloud plant;   ///< the points left: the plant (and noise for the outlier filters)
  MergedCloud in_box;  ///< every point inside the crop box, before removal (e.g. for ICP)
  /// Height of the soil surface at the pot axis, base frame z (metres): height zero of the
  /// traits. NaN when no soil was found (see warnings).
  double soil_height_m = 0.0;
  bool soil_found = false;
  double soil_tilt_rad = 0.0;  ///< tilt of the fitted soil plane from horizontal
  double soil_noise_m = 0.0;   ///< robust standard deviation of the soil points around it
  bool pot_found = false;
  Eigen::Vector2d pot_center_xy = Eigen::Vector2d::Zero();  ///< pot axis, base frame
  double pot_radius_m = 0.0;      ///< outer radius of the rim, without the margin
  double pot_rim_height_m = 0.0;  ///< z of the rim top (the soil height when no rim is seen)
  Eigen::Vector2d stem_xy = Eigen::Vector2d::Zero();  ///< stem axis just above the soil
  /// Walls found, as planes n.p + d = 0 with unit horizontal n pointing towards the pot.
  std::vector<Eigen::Vector4d> walls;
  std::size_t input_points = 0;
  std::size_t outside_box = 0;  ///< including non-finite points
  std::size_t table_points = 0;
  std::size_t pot_soil_points = 0;
  std::size_t wall_points = 0;
  std::vector<std::string> warnings;
};

/// Keeps the points of `cloud` inside the workspace crop box and removes the table, the pot
/// with its soil and a wall behind the plant, finding each from the data.
///
/// The soil is the densest height-histogram bin in the lowest soil_search_height_m of the
/// box, refined by a least-squares plane through the points near it; its height at the pot
/// axis becomes the height zero of the traits (the coordinates are not shifted). The pot
/// axis and radius come from a circle fit to the densest ring around the soil, its rim from
/// the height histogram of that ring. Inside the pot's cylinder everything up to the rim
/// (plus margin) goes, except a thin cylinder around the stem, which is cut at the soil (plus
/// margin); leaves hanging over the rim outside the cylinder stay. A wall is the largest
/// vertical plane (RANSAC on the horizontal projection) far enough from the pot axis.
/// Never fails: empty or non-finite input, nothing in the box, no soil or no pot give an
/// empty or partly cleaned result with warnings saying what was not found. Re-entrant.
CropResult cropToWorkspace(const MergedCloud& cloud, const Workspace& workspace,
                           const CropParams& params = {});

}  // namespace phenoarm::core
