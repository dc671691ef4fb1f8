// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/leaf_skeleton.h"
#include "core/plant_traits.h"
#include "core/session.h"
#include "core/stem_leaf_segmentation.h"
#include "core/view_merge.h"

namespace phenoarm::core {

/// Which stem diameter becomes PlantTraits::stem_diameter_m (both are always reported).
enum class StemDiameterMethod {
  /// Circle fit to the stem points across the axis (the views together cover about half the
  /// circumference), at mid-height between soil and top collar.
  CylinderFit,
  /// The stem-diameter seed paper's projected-silhouette width: in each view, the area of
  /// the stem's pixels projected on the image plane over the stem's visible length; the
  /// median over views. Needs the view origins; mixed edge pixels count (their lateral
  /// position is right even when their range is not).
  Silhouette,
};

/// Parameters of measurePlantTraits. Lengths in metres.
struct TraitsParams {
  LeafSkeletonParams skeleton;
  StemDiameterMethod diameter_method = StemDiameterMethod::Silhouette;
  /// Points below this confidence count as mixed pixels (rays for tip recovery, stem
  /// silhouette), not as surface samples; as SegmentationParams::min_confidence.
  float min_confidence = 0.5f;
  /// Slices along the skeleton for the width profile (width = widest slice, area = integral).
  double width_slice_m = 0.01;
  /// Added to each slice's width: a pixel straddling the blade's margin is mixed and
  /// filtered, so the trusted samples stop about half a pixel inside each margin (one
  /// SR4000 pixel is 3 mm at 0.7 m).
  double width_edge_allowance_m = 0.003;
  /// The width is the widest slice from this fraction of the length on (the area takes
  /// every slice, each at most that wide). A maize blade is widest about half way (the
  /// simulated ones at 50-60 %); towards its base it meets the stem, the sheath and the other
  /// leaves' bases, whose points widen the slices there. bench-pipeline --plants 320 (seeds
  /// 1000+ / 20000+), leaf width error median 15.1 / 14.6 -> 14.5 / 14.2 %, mean 34.0 / 33.8
  /// -> 24.7 / 24.8 % (0 = every slice; 0.25 and 0.4 gave a mean of 25.7 and 22.7 % on 1000+).
  double width_from_fraction = 0.3;
  /// Leaf points lower than this above the soil do not shape the width or the area (its
  /// slices there count as unseen), unless the whole leaf is that low: a drooping bottom
  /// leaf's tip lies on the soil, where soil and pot-rim samples join it and widened it 1.5 to
  /// 3 times. The length still counts them. bench-error-breakdown --plants 64 (seeds 1000+),
  /// collared-leaf width |error| mean 24.6 % at 0, 22.5 at 0.008, 21.0 at 0.012, 18.8 at 0.02
  /// (15.0 at 0.03, where 3 leaves lost their width); bench-pipeline --plants 320 --seed 20000
  /// at 0.02: width mean 24.8 -> 20.2 %, area mean 32.7 -> 27.9 %, medians unchanged.
  double width_soil_clearance_m = 0.02;
  /// Points within this distance of the leaf centre give its surface normal (local PCA).
  double normal_radius_m = 0.015;
  /// The stem diameter is measured over this fraction of the stem height around mid-height.
  double diameter_band_fraction = 0.5;
  /// The whorl leaf's base lies this far above the top collar on the axis (where it leaves
  /// the sheath of the top collared leaf).
  double whorl_base_above_collar_m = 0.002;
  /// The whorl leaf's tip allowance instead of skeleton.tip_allowance_m: rolled, it looks
  /// narrower than a flat blade, so more of its tapering tip is below two pixels wide.
  /// bench-error-breakdown (seeds 5000+, not the benchmark's): whorls came out 3.5 % short
  /// with 10 mm, 1.8 % long with 20 mm (|error| median 7.0 -> 3.3 %).
  double whorl_tip_allowance_m = 0.020;
};

/// Camera centre of each view in the base frame (T_base_flange * T_flange_tof), in the
/// order of the session's views, as MergedCloud::view_index counts them.
std::vector<Eigen::Vector3d> viewOrigins(const SessionManifest& manifest);

/// Measures the plant's traits from its segmentation: leaf count, per-leaf skeleton, length,
/// width, area, angles, base, tip, centre and normal; stem height (soil to the top collar:
/// the base of the highest collared leaf, not the whorl), plant height and stem diameter.
///
/// `cloud` is the cloud `segmentation` was made from (same points, same order);
/// `view_origins_base` (see viewOrigins) enables tip recovery from mixed-pixel rays and the
/// silhouette diameter, and may be empty. `view_samples`, when given, are every sample of the
/// views before any filter (mixed pixels included) for the silhouette: the flying-pixel
/// filter deletes the stem's edge pixels, which made silhouettes ~1.8 mm narrow. A trait
/// that cannot be measured stays empty with the reason in `warnings`, which start with the
/// segmentation's own. Never fails; re-entrant.
PlantTraits measurePlantTraits(const MergedCloud& cloud, const StemLeafSegmentation& segmentation,
                               const std::vector<Eigen::Vector3d>& view_origins_base,
                               const TraitsParams& params = {},
                               const MergedCloud* view_samples = nullptr);

}  // namespace phenoarm::core
