// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geodesic_branches.h"
#include "core/leaf_skeleton.h"
#include "core/stem_axis.h"
#include "core/stem_trunk.h"
#include "core/view_merge.h"

namespace phenoarm::core {

/// Which stem/leaf segmentation runs.
enum class SegmentationMethod {
  /// The thesis method: the densest column of the points projected on the horizontal axes
  /// is the stem, from the soil to its highest point (so it swallows the upright whorl
  /// leaf); Euclidean cluster extraction splits the rest into leaves.
  Thesis,
  /// The stem and whorl traced as one column (stem_trunk.h) from a RANSAC axis; leaves are
  /// the Euclidean clusters around it (below the other leaves, shorter ones too:
  /// min_bottom_leaf_reach_m), each rooted at the stem by its skeleton extended to the stem
  /// surface. The top collar is the highest base of a leaf that leaves the stem sideways; the
  /// column above it, and steep or short clusters leaning out of it, are the whorl; longer
  /// flat clusters above it are unfolded leaves of their own unless they leave at the whorl's
  /// top (unfolded_max_base_share), a whorl that forks is a leaf per branch (split_whorl), and
  /// a whorl that is only a sliver lining the top leaf is that leaf's lower part
  /// (whorl_sliver_max_share).
  Robust,
};

/// Parameters of segmentStemLeaves. Lengths in metres, base frame (+z up).
struct SegmentationParams {
  SegmentationMethod method = SegmentationMethod::Robust;
  /// Points below this confidence are mixed or weak pixels: they do not shape the stem or
  /// the leaves (they are labelled afterwards by their nearest trusted neighbour). 0 trusts
  /// every point; clouds without confidence are trusted throughout.
  float min_confidence = 0.5f;
  /// Points lower than soil height + this are soil noise, never plant.
  double soil_margin_m = 0.004;
  /// Every length here suits plants up to this tall (V2 to V5 seedlings, which the station
  /// frames up to about 0.5 m). A taller plant (99 % of its points below its height) is
  /// segmented as its likeness shrunk to this height about the soil, so its organs keep the
  /// proportions to these lengths; what was found is grown back (length_scale in the result).
  /// The sensor's lengths (soil_margin_m, trunk.width_bias_m) are not scaled, and neither is
  /// measurePlantTraits, which measures the grown-back organs with its own lengths. 0 turns
  /// this off.
  double design_plant_height_m = 0.5;
  double cluster_tolerance_m = 0.008;  ///< Euclidean clustering linkage distance
  std::size_t min_leaf_points = 6;     ///< smaller clusters are noise
  /// Robust: the whorl (the trunk's column above the top collar) needs min_leaf_points
  /// points counting its mixed ones (below min_confidence), of which at least this many
  /// trusted to trace it: a V2 seedling's rolled whorl is a few millimetres across.
  std::size_t min_whorl_trusted_points = 2;
  /// A cluster that does not touch the trunk (see max_attach_gap_m) needs this many points
  /// to count as a leaf whose base is hidden; smaller ones are noise or cut-off tips. A
  /// short, narrow bottom leaf is mostly mixed pixels and keeps only 10-25 trusted ones: at
  /// 20, 12 of 320 simulated plants lost it (bench-pipeline --plants 320: leaf count exact
  /// 85.3 % at 20, 87.2 % at 10, spurious leaves 17 and 18).
  std::size_t min_detached_leaf_points = 10;

  // Thesis method.
  double thesis_bin_m = 0.004;              ///< histogram bin along each horizontal axis
  double thesis_stem_half_width_m = 0.008;  ///< the stem column: this far around the peak
  std::size_t thesis_min_cluster_points = 25;  ///< smaller Euclidean clusters are noise

  // Robust method.
  StemTrunkParams trunk;
  /// Splits clusters that hold two organs where their geodesic skeleton branches.
  GeodesicBranchParams branches;
  /// Roots each leaf cluster at the stem (its base: skeleton extended to the stem surface).
  LeafSkeletonParams skeleton;
  /// A cluster is a leaf only when it reaches this far beyond the trunk (else it is the
  /// trunk's ragged edge or noise).
  double min_leaf_reach_m = 0.015;
  /// ... except below the stem's other leaves, where it is bare: there a cluster touching the
  /// trunk (within cluster_tolerance_m) with at least fragment_max_points points that reaches
  /// this far beyond it, and whose lowest point lies below the base of every other cluster
  /// taken as an organ, is the first leaf, short and young (3 of the 40 seg4maize real plants:
  /// 12-15 mm beyond the trunk, 100-200 points, 27-46 mm above the soil; the trunk's ragged
  /// edge there holds at most 26 points within 4 mm). It never sets the top collar. What
  /// reaches down to within cluster_tolerance_m of the soil cut (soil_margin_m) is the stem's
  /// foot with soil clutter (5 of 640 simulated plants). 0 turns this off.
  double min_bottom_leaf_reach_m = 0.008;
  /// A cluster whose base-to-tip chord rises this steeply, from at or above the top collar,
  /// is the whorl leaf leaning out of the trunk, not a collared leaf.
  double whorl_min_elevation_rad = 1.12;
  /// Only leaves whose nearest point lies within this distance of the trunk surface set the
  /// top collar (a blade cut off from the stem by an occluder has an uncertain base).
  double max_attach_gap_m = 0.025;
  /// A longer leaf farther away than that may still be the top collared one: its collar is
  /// estimated below its first traced point assuming the hidden part rose at this elevation
  /// (see raiseCollarForDetachedLeaves); 0 turns this off.
  double detached_insertion_elevation_rad = 0.87;
  /// Pieces of one leaf (cut by an occluder or a thin stretch) are joined across gaps up to
  /// this size when one of them is small (fewer than fragment_max_points) or does not touch
  /// the trunk.
  double fragment_gap_m = 0.02;
  std::size_t fragment_max_points = 40;
  /// ... and only leaves reaching this far beyond the trunk: the top collared leaf is among
  /// the longest, while fragments of the opening whorl leaf hug the trunk.
  double min_collar_reach_m = 0.04;
  /// A cluster attached above the top collar whose base-to-tip chord still rises (a young
  /// blade has not drooped) but no steeper than a collared leaf's (55 deg or less, see
  /// rootCandidate), that holds at least fragment_max_points points and reaches this far
  /// beyond the trunk, or this many stem radii when that is farther, is a leaf that has
  /// already unfolded out of the whorl: it counts as a leaf of its own, as a grower counts it
  /// (the seg4maize real plants label each unfolding leaf). Other clusters there (the
  /// whorl's own tip bending over, fragments) are the whorl leaning out of the trunk.
  /// min_unfolded_reach_m = 1 turns the rule off.
  double min_unfolded_reach_m = 0.02;
  double min_unfolded_reach_radii = 4;
  double unfolded_max_elevation_rad = 0.96;
  /// ... and that leaves the whorl no higher than this share of the whorl's height above the
  /// top collar: the inner leaves rise on beside an unfolded leaf, so a blade leaving at the
  /// whorl's very top is the whorl's own tip bending away (one of the 40 seg4maize real
  /// plants, at 91 %; the unfolded leaves of the others leave at 53-72 %). 1 or more turns this
  /// off.
  double unfolded_max_base_share = 0.8;
  /// The whorl holds the unfolding leaf and, inside it, the next one, whose tip can show
  /// beside it (the seg4maize real plants label both). Where the whorl's skeleton forks into
  /// side branches of at least `branches.min_branch_m` and fragment_max_points points, each
  /// is a whorl leaf of its own beside the main branch, which keeps the smaller side branches
  /// (simulated whorls never fork: bench-pipeline is unchanged).
  bool split_whorl = true;
  /// The whorl (the trunk column above the top collar, with the steep clusters leaning out of
  /// it) may be no whorl but the lower part of the top leaf, which has opened and rises
  /// steeply from there (4 of the 40 seg4maize real plants, which label no whorl beside it):
  /// then its highest point and at least half of its points lie within cluster_tolerance_m
  /// of that leaf, and it holds under this share of the leaf's points. It is joined to that
  /// leaf. A whorl of its own rises free at its tip (bench-pipeline's simulated plants: the
  /// same leaf counts on seeds 1000+; on 20000+ exact 92.2 -> 92.8 %). 0 turns this off.
  double whorl_sliver_max_share = 0.15;
};

/// One segmented leaf.
struct SegmentedLeaf {
  /// 1-based, bottom to top by base height, whorl leaves last; label leafLabel(index)
  int index = 0;
  std::vector<std::size_t> points;  ///< indices into the input cloud (trusted points only)
  /// The unfolding top leaf, leaving the stem along its axis (or, when the whorl forks, each
  /// of its branches: see split_whorl)
  bool whorl = false;
  Eigen::Vector3d base_base = Eigen::Vector3d::Zero();  ///< estimated collar (see Robust)
  /// Robust: the midrib traced through the leaf's points (traceLeafMidrib with
  /// SegmentationParams::skeleton), before cutting at the stem and completing base and tip;
  /// empty for the whorl and in the thesis method (measurePlantTraits traces those).
  std::vector<Eigen::Vector3d> midrib_base;
};

/// What segmentStemLeaves found, per input point and per organ.
struct StemLeafSegmentation {
  /// Per input point: kLabelStem, leafLabel(k) or kLabelBackground (noise, soil, unassigned).
  std::vector<std::uint32_t> labels;
  std::vector<std::size_t> stem_points;  ///< trusted points of the stem
  std::vector<SegmentedLeaf> leaves;     ///< bottom to top
  std::optional<StemAxis> stem;          ///< axis and radius; empty when no stem was found
  /// Height (base z) of the stem's top: the top collar (Robust), or the highest stem point
  /// (Thesis). Empty without a stem.
  std::optional<double> stem_top_z;
  double soil_height_m = 0;
  std::size_t trusted_points = 0;  ///< points at or above min_confidence
  /// Plant height over SegmentationParams::design_plant_height_m when it was segmented shrunk
  /// by that factor; 1 otherwise.
  double length_scale = 1;
  std::vector<std::string> warnings;
  double elapsed_ms = 0;
};

/// Splits a cleaned plant cloud (table, pot, soil, background and outliers already removed;
/// base frame) into stem and leaves. `soil_height_m` is the soil surface z (height zero).
/// Only `points_base` and, when present, `confidence` of the cloud are used.
///
/// Never fails: an empty cloud, no stem or no leaves give an empty result with a warning
/// saying what was not found (a plant taller than design_plant_height_m gets one saying it
/// was segmented shrunk). Deterministic and re-entrant.
StemLeafSegmentation segmentStemLeaves(const MergedCloud& cloud, double soil_height_m,
                                       const SegmentationParams& params = {});

/// As above for bare positions (every point trusted).
StemLeafSegmentation segmentStemLeaves(const std::vector<Eigen::Vector3f>& points_base,
                                       double soil_height_m, const SegmentationParams& params = {});

}  // namespace phenoarm::core
