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
  /// Origin at the skeleton midpoint by arc length; z = surface normal (upper side);
  /// x = the triangle normal made orthogonal to z; y = z x x (along the midrib).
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
};

/// The point at half the arc length of a polyline (empty polyline: zero).
Eigen::Vector3d polylineMidpoint(const std::vector<Eigen::Vector3d>& polyline);

/// Builds the frame from leaf.skeleton_base and leaf.center_normal_base: the triangle of the
/// first, arc-length middle and last skeleton points gives one normal, the surface normal the
/// other, their cross product the third axis. InvalidInput when the skeleton has fewer than 3
/// points or zero length, or the normal is missing, not finite, zero, or parallel to the
/// triangle normal.
core::Result<LeafTargetFrame> leafTargetFrame(const core::LeafTraits& leaf,
                                              const LeafFrameOptions& options = {});

}  // namespace phenoarm::devices
