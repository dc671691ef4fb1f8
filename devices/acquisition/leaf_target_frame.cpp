// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/leaf_target_frame.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "core/leaf_skeleton.h"

namespace phenoarm::devices {

namespace {

/// Below this (relative to the chord length squared) the triangle has no usable normal.
constexpr double kDegenerateRatio = 1e-9;
/// Below this the normal and the triangle normal are too close to parallel to span a frame.
constexpr double kMinSine = 1e-6;

core::Error frameError(const core::LeafTraits& leaf, const std::string& what) {
  return core::makeError(core::ErrorCode::InvalidInput,
                         "Leaf " + std::to_string(leaf.index) + ": no centre frame, " + what);
}

/// The whorl leaf stands upright, rolled: the pipeline gives it a level normal facing the
/// broad side of the roll (surfaceNormal in core/plant_traits_measure.cpp), which may face
/// away from the arm. That side is kept when it lies within 45 deg of the level direction from
/// the centre to the viewpoint (the pose search tilts up to 40 deg more); else, or without a
/// normal, the whorl is imaged from the viewpoint's side, where the cameras saw it. Empty
/// without a viewpoint or when the viewpoint is straight above or below.
std::optional<Eigen::Vector3d> whorlFacing(const Eigen::Vector3d& centre,
                                           const std::optional<Eigen::Vector3d>& viewpoint,
                                           const std::optional<Eigen::Vector3d>& face) {
  if (!viewpoint) return std::nullopt;
  Eigen::Vector3d d = *viewpoint - centre;
  d.z() = 0;
  if (d.norm() < 1e-6) return std::nullopt;
  d.normalize();
  if (face && face->allFinite() && face->norm() > 1e-12) {
    Eigen::Vector3d f = face->normalized();
    if (f.dot(d) < 0) f = -f;
    if (f.dot(d) >= std::cos(45.0 * M_PI / 180.0)) return f;
  }
  return d;
}

}  // namespace

Eigen::Vector3d polylineMidpoint(const std::vector<Eigen::Vector3d>& p) {
  if (p.empty()) return Eigen::Vector3d::Zero();
  double total = 0;
  for (std::size_t i = 1; i < p.size(); ++i) total += (p[i] - p[i - 1]).norm();
  double remaining = total / 2;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double seg = (p[i] - p[i - 1]).norm();
    if (seg > 0 && remaining <= seg) return p[i - 1] + (remaining / seg) * (p[i] - p[i - 1]);
    remaining -= seg;
  }
  return p.back();
}

Eigen::Vector3d leafCentreOnSkeleton(const std::vector<Eigen::Vector3d>& skeleton,
                                     double base_overshoot_m, double tip_shortfall_m) {
  const double length = core::polylineLength(skeleton);
  const double arc = std::clamp(0.5 * (length + base_overshoot_m + tip_shortfall_m), 0.0, length);
  return core::pointAtArc(skeleton, arc);
}

core::Result<LeafTargetFrame> leafTargetFrame(const core::LeafTraits& leaf,
                                              const LeafFrameOptions& options) {
  const std::vector<Eigen::Vector3d>& s = leaf.skeleton_base;
  if (s.size() < 3)
    return frameError(leaf, "its skeleton has " + std::to_string(s.size()) +
                                " points (needs at least 3); re-run the leaf segmentation.");
  const Eigen::Vector3d first = s.front(), last = s.back();
  const Eigen::Vector3d chord = last - first;
  if (!chord.allFinite() || chord.squaredNorm() <= 0)
    return frameError(leaf, "its skeleton starts and ends at the same point.");
  const Eigen::Vector3d mid =
      leaf.whorl ? polylineMidpoint(s)
                 : leafCentreOnSkeleton(s, options.base_overshoot_m, options.tip_shortfall_m);
  const std::optional<Eigen::Vector3d> whorl_face =
      leaf.whorl ? whorlFacing(mid, options.viewpoint_base, leaf.center_normal_base) : std::nullopt;
  if (!whorl_face && !leaf.center_normal_base)
    return frameError(leaf, "the surface normal at the centre is missing; estimate normals "
                            "on the leaf points first.");
  Eigen::Vector3d n = whorl_face ? *whorl_face : *leaf.center_normal_base;
  if (!n.allFinite() || n.norm() < 1e-12)
    return frameError(leaf, "the surface normal at the centre is zero or not finite.");
  n.normalize();

  // Towards the cameras: the upper side, or the given viewpoint.
  const Eigen::Vector3d toward =
      options.viewpoint_base ? Eigen::Vector3d(*options.viewpoint_base - mid)
                             : Eigen::Vector3d::UnitZ();
  if (n.dot(toward) < 0) n = -n;

  LeafTargetFrame f;
  Eigen::Vector3d t = (mid - first).cross(chord);
  if (t.norm() <= kDegenerateRatio * chord.squaredNorm()) {
    t = n.cross(chord);  // a straight midrib: the across-leaf direction
    f.triangle_degenerate = true;
  }
  if (t.norm() < 1e-12) return frameError(leaf, "the surface normal is parallel to the midrib.");
  t.normalize();
  f.triangle_normal = t;

  Eigen::Vector3d x = t - t.dot(n) * n;
  if (x.norm() < kMinSine)
    return frameError(leaf, "the surface normal is parallel to the skeleton triangle's normal.");
  x.normalize();
  f.T_base_leaf.linear().col(0) = x;
  f.T_base_leaf.linear().col(1) = n.cross(x);
  f.T_base_leaf.linear().col(2) = n;
  f.T_base_leaf.translation() = mid;
  return f;
}

}  // namespace phenoarm::devices
