// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/stem_axis.h"

namespace phenoarm::core {

/// Parameters of the stem axis search and trunk trace. Lengths in metres, base frame.
struct StemTrunkParams {
  /// RANSAC lines may tilt this much from vertical: a potted seedling stands near upright,
  /// and a looser bound lets a line through the stem base and a leaf win.
  double max_tilt_rad = 0.15;
  double inlier_m = 0.006;        ///< RANSAC inlier distance from the line
  int ransac_iterations = 400;
  double search_height_m = 0.30;  ///< RANSAC candidates up to this height above the soil
  int ransac_seed = 1;            ///< deterministic RANSAC
  /// The trunk holds the points within the stem radius plus this of the trace.
  double margin_m = 0.005;
  double slice_m = 0.004;     ///< the column grows in slices of this height ...
  double max_gap_m = 0.025;   ///< ... until it finds no point for this long
  double min_radius_m = 0.0015;  ///< floor of the fitted stem radius (a V1 seedling)
  /// Subtracted from the stem's widest chord: edge pixels whose centres lie up to half a
  /// pixel beyond the silhouette widen it by about one pixel footprint (3.5 mm at 0.8 m).
  double width_bias_m = 0.0035;
};

/// The stem and the whorl leaf's lower part as one column: slice centres in the horizontal
/// plane, bottom to top. Empty when no stem was found.
struct StemTrunk {
  std::vector<double> z;                ///< slice heights, ascending
  std::vector<Eigen::Vector2d> centre;  ///< xy of the column at each height
  double radius = 0;                    ///< points this close to the trace belong to it

  bool empty() const { return z.empty(); }
  /// The trace's xy at height zz, interpolated, held constant beyond its ends.
  Eigen::Vector2d at(double zz) const;
  /// Horizontal distance of p from the trace at p's height.
  double distance(const Eigen::Vector3f& p) const;
  /// Within the radius and no more than `slack` beyond the trace's ends in height.
  bool contains(const Eigen::Vector3f& p, double slack) const;
};

/// The stem axis by RANSAC over near-vertical lines through `candidates` (indices into
/// `points`) up to params.search_height_m above the soil, refined by least squares on the
/// inliers and re-centred by fitStemCircle. Empty when fewer than 8 points fit any line.
std::optional<StemAxis> findStemAxis(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<std::size_t>& candidates, double soil_height_m,
                                     const StemTrunkParams& params);

/// The column of `axis`: slices from the lowest candidate within the trunk radius of the
/// axis upwards, as long as gaps stay below max_gap_m. The stem is straight and the whorl
/// leaf leaves it steeply, so the column holds the stem and the whorl's lower part; what of
/// the whorl leans out of it is found as a steep cluster.
StemTrunk traceStemTrunk(const std::vector<Eigen::Vector3f>& points, const std::vector<std::size_t>& candidates,
                         const StemAxis& axis, const StemTrunkParams& params);

/// A straight axis through the trace centres between heights z0 and z1 (least squares),
/// with its radius and centre from fitStemCircle on the `stem` points. Empty when fewer
/// than two trace slices lie in [z0, z1].
std::optional<StemAxis> fitStemAxis(const std::vector<Eigen::Vector3f>& points, const std::vector<std::size_t>& stem,
                                    const StemTrunk& trunk, double z0, double z1, double soil_height_m,
                                    const StemTrunkParams& params);

/// Trimmed geometric circle fit of the points projected along axis.direction: re-centres
/// the axis on the stem (the cameras see only its front, so the points' centroid lies in
/// front of the axis) and sets its radius. Points more than 2.5 robust sigmas off the
/// circle (leaf bases at the collars) are dropped in three rounds. With fixed_radius_m > 0
/// only the centre is fitted, which a half-seen circle constrains far better. False, leaving `axis`
/// unchanged, when fewer than 8 points remain or the fit is implausible (radius outside
/// 1..20 mm, centre moved more than 10 mm).
bool fitStemCircle(const std::vector<Eigen::Vector3f>& points, const std::vector<std::size_t>& indices,
                   StemAxis& axis, double fixed_radius_m = 0);

/// Stem diameter from its width: in each slice of the trace between z0 and z1, the largest
/// horizontal distance between two of its points (the cameras together see about half the
/// circumference, so the widest chord is the diameter; lateral positions are far less noisy
/// than ranges); the median over slices, so slices widened by a leaf base do not count. 0
/// when fewer than three slices have two points.
double stemWidthFromSlices(const std::vector<Eigen::Vector3f>& points, const std::vector<std::size_t>& column,
                           const StemTrunk& trunk, double z0, double z1, double slice_m);

}  // namespace phenoarm::core
