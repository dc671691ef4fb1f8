// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

#include <Eigen/Core>

#include "core/plant_traits.h"
#include "core/result.h"
#include "core/types.h"

/// The thesis's leaf centre frame: where the DSLR (or the gripper) is brought on a leaf.
namespace phenoarm::devices {

/// The centre frame of one leaf, base frame, metres.
struct LeafTargetFrame {
  /// Origin at the leaf's expected arc-length midpoint on the skeleton (leafCentreOnSkeleton:
  /// the skeleton midpoint corrected for its known end biases); z = surface normal (upper
  /// side); x = the triangle normal made orthogonal to z; y = z x x (along the midrib).
  core::Pose T_base_leaf = core::Pose::Identity();
  Eigen::Vector3d triangle_normal = Eigen::Vector3d::Zero();  ///< unit, before orthogonalising
  /// True when first, middle and last points are (nearly) collinear: the triangle normal was
  /// then taken as normal x chord, the direction it has for a midrib arched along the normal.
  bool triangle_degenerate = false;

  Eigen::Vector3d center() const { return T_base_leaf.translation(); }
  Eigen::Vector3d normal() const { return T_base_leaf.linear().col(2); }
};

struct LeafFrameOptions {
  /// Orient the surface normal towards this point (e.g. the cameras); unset: towards z >= 0.
  std::optional<Eigen::Vector3d> viewpoint_base;
  /// The pipeline's skeleton starts about this far before the true leaf base (inside the
  /// stem): median 2.1 mm on simulated plants of seeds 1..40 (3.5 mm on 101..140), measured
  /// along the true midrib by bench-targeting. 0 with tip_shortfall_m 0: the thesis's centre.
  double base_overshoot_m = 0.002;
  /// ... and ends about this far short of the true tip even with its tip allowance: the
  /// narrowest part of a tapering tip, which no ToF pixel sees (median 7.4 mm on seeds 1..40,
  /// 6.5 mm on 101..140). Both biases put the plain skeleton midpoint 4.8 mm (median) towards
  /// the base; the two together (4.5 mm of shift) bring the median |error along the midrib|
  /// from 6.0 to 4.0 mm on seeds 1..40 and from 6.0 to 3.7 mm on 101..140.
  /// Corrected here, not in the skeleton: the two biases cancel in the leaf length but add up
  /// in the centre, and a tip allowance 7 mm longer worsened the leaf-length error (mean
  /// |error| 5.8 -> 7.1 %, bench-error-breakdown, 32 plants).
  /// Neither applies to the whorl leaf (leaf.whorl): its skeleton starts at an anchor above
  /// the top collar and has its own tip allowance; its centre's bias (-5.4 mm median on seeds
  /// 1..40, -2.2 mm on 101..140) is not stable enough to correct.
  double tip_shortfall_m = 0.007;
};

/// The point at half the arc length of a polyline (empty polyline: zero).
Eigen::Vector3d polylineMidpoint(const std::vector<Eigen::Vector3d>& polyline);

/// Where the leaf's true arc-length midpoint lies on its measured skeleton (base to tip)
/// when the skeleton starts `base_overshoot_m` before the true base and ends
/// `tip_shortfall_m` short of the true tip: the point at arc (L + base_overshoot_m +
/// tip_shortfall_m) / 2 of the skeleton's length L, clamped to the skeleton (negative
/// values move it the other way). Empty skeleton: zero.
Eigen::Vector3d leafCentreOnSkeleton(const std::vector<Eigen::Vector3d>& skeleton,
                                     double base_overshoot_m, double tip_shortfall_m);

/// Builds the frame from leaf.skeleton_base and leaf.center_normal_base: the triangle of the
/// first, centre (leafCentreOnSkeleton with the options' end biases, none for a whorl leaf)
/// and last skeleton points gives one normal, the surface normal the other, their cross
/// product the third axis. The normal is used as given (the pipeline estimates it at the
/// plain midpoint, a few mm away), except for the rolled whorl leaf with a viewpoint: its
/// level normal when that lies within 45 deg of the level direction from its centre to the
/// viewpoint, else (or when it has none) that direction. InvalidInput when the skeleton has
/// fewer than 3 points or zero length, or the normal is missing, not finite, zero, or
/// parallel to the triangle normal.
core::Result<LeafTargetFrame> leafTargetFrame(const core::LeafTraits& leaf,
                                              const LeafFrameOptions& options = {});

}  // namespace phenoarm::devices
