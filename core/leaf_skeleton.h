// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "core/stem_axis.h"

namespace phenoarm::core {

/// How a leaf's midrib is traced through its points.
enum class SkeletonMethod {
  /// The thesis fit: a straight line x = k y + b in plan and z a polynomial of the distance
  /// along it in that vertical plane. Departs from the thesis in one way: the plan frame is
  /// turned so that its y axis is the leaf's principal horizontal direction (the thesis fitted
  /// in the camera frame, where leaves stood across the view), so any azimuth can be fitted.
  /// Cannot follow a leaf that curves in plan or hangs past vertical.
  Thesis,
  /// A geodesic midrib: the leaf's points are sliced by their geodesic distance from the
  /// base over a radius graph, the slice centroids smoothed into a polyline. Follows any
  /// azimuth and shape, including drooping and hooked leaves.
  Geodesic,
};

/// Samples that were not trusted for the leaf's shape (low confidence: mixed pixels) with
/// the camera centre each was seen from. A mixed pixel at a thin tip measures a range between
/// the tip and the background, so its point lies behind the tip, but its viewing ray passes
/// through the tip: that is what tip recovery uses. Parallel arrays, base frame, metres.
struct RaySamples {
  std::vector<Eigen::Vector3f> points_base;
  std::vector<Eigen::Vector3f> origins_base;
  std::vector<int> view_index;  ///< which view each sample came from (0-based)
};

/// Parameters of fitLeafSkeleton. Lengths in metres.
struct LeafSkeletonParams {
  SkeletonMethod method = SkeletonMethod::Geodesic;
  /// Order of the thesis method's z polynomial (the thesis used 2 to 4).
  int thesis_polynomial_order = 3;
  /// Points closer than this are graph neighbours: about three times the sample spacing of
  /// a ToF camera at 0.8 m (3.5 mm), so the graph stays connected through noise.
  double neighbour_radius_m = 0.010;
  /// Width of a geodesic slice; each slice gives one skeleton node.
  double slice_m = 0.006;
  /// Passes of a (1/4, 1/2, 1/4) smoothing of the inner nodes against range noise.
  int smoothing_passes = 2;
  /// Parts of a leaf separated by an occluder are joined across gaps up to this size.
  double max_gap_m = 0.04;
  /// The skeleton root: points within this distance of the root point.
  double root_band_m = 0.005;
  /// A skeleton node this close to the stem surface touches it: the leaf starts at the last
  /// such node seen from the tip (the part before it runs along the stem).
  double stem_touch_margin_m = 0.005;
  /// Extend the base along the skeleton's first direction to the stem surface (the collar),
  /// which the pot rim or the stem itself often hides, by at most this much.
  double max_base_extension_m = 0.06;
  /// The base extension's direction: the skeleton's first direction blended with the
  /// horizontal direction towards the stem axis by this weight (0..1). Chosen with
  /// bench-error-breakdown on seeds unlike the benchmark's: 0 put simulated collars 5.5 mm
  /// low, 0.5 put them 3 mm high, 0.3 within 0.5 mm.
  double base_inward_weight = 0.3;
  /// Extend the tip along the skeleton's last direction as far as mixed-pixel rays support
  /// it (see RaySamples), by at most this much; 0 turns ray tip recovery off. Off by
  /// default: on simulated plants seen from 40 degrees it lengthened leaves by 1 % (median)
  /// but ran low leaves' tips on along soil and pot mixed pixels (+20 to +70 %), raising the
  /// mean error from 6.9 to 8.6 % (bench-error-breakdown, 64 plants).
  double max_tip_extension_m = 0.0;
  /// A ray supports the tip extension where it passes within this distance of it.
  double tip_ray_tolerance_m = 0.003;
  /// Supported stretches of the extension must not be interrupted by more than this.
  double tip_ray_max_gap_m = 0.008;
  /// Added to the tip along the last direction: the part of a tapering tip narrower than
  /// about a third of a pixel, which no pixel sees.
  /// 10 mm: a tip narrower than about two pixels (6 mm at 0.7 m) is never seen whole, and
  /// a maize blade tapering over its outer half to a point (width/length about 0.09) is that
  /// narrow over its last ~20 mm, of which ray recovery finds about half (bench-error-
  /// breakdown: without it leaves came out 5 % short, with it 1 % long, median).
  double tip_allowance_m = 0.010;
};

/// Where a leaf starts, for rooting and extending its skeleton.
struct LeafBaseHint {
  /// The stem the leaf grows from: the root is the leaf's part nearest the axis and the base
  /// is extended to the stem surface (axis distance radius_m).
  std::optional<StemAxis> stem;
  /// A fixed base point instead (e.g. the top collar for the whorl leaf, whose base is on
  /// the axis): the root is the part nearest it and the skeleton starts exactly there.
  std::optional<Eigen::Vector3d> anchor_base;
  /// Where to root the skeleton when the caller knows better than "nearest the axis" (e.g.
  /// the cluster's lowest contact with a leaning stem trace): the part nearest this point.
  std::optional<Eigen::Vector3d> root_base;
};

/// A leaf's midrib polyline and how it was completed.
struct LeafSkeleton {
  std::vector<Eigen::Vector3d> polyline_base;  ///< base to tip, at least two points
  double length_m = 0;                         ///< arc length of the polyline
  double base_extension_m = 0;  ///< part added at the base to reach the stem or anchor
  double tip_extension_m = 0;   ///< part added at the tip by ray recovery and allowance
  std::size_t points_used = 0;  ///< points that entered the fit (connected to the root)
};

/// A traced midrib before its base and tip are completed (see completeLeafSkeleton).
struct LeafMidrib {
  std::vector<Eigen::Vector3d> polyline_base;  ///< base to tip, at least two points
  std::size_t points_used = 0;                 ///< points connected to the root
};

/// The first half of fitLeafSkeleton: the midrib through the leaf's points, oriented base to
/// tip by `hint`, without cutting it at the stem, extending its base or recovering its tip.
/// Fails as fitLeafSkeleton. The expensive half: callers that try several stem axes trace
/// once and complete per axis.
Result<LeafMidrib> traceLeafMidrib(const std::vector<Eigen::Vector3f>& points_base, const LeafBaseHint& hint,
                                   const LeafSkeletonParams& params);

/// The second half of fitLeafSkeleton: cuts the midrib where it last touches the stem (seen
/// from the tip) and extends its base to the stem surface or the anchor, then recovers the
/// tip from `rays` (may be null) and adds the tip allowance. Never fails.
LeafSkeleton completeLeafSkeleton(const LeafMidrib& midrib, const LeafBaseHint& hint, const LeafSkeletonParams& params,
                                  const RaySamples* rays = nullptr);

/// Traces the midrib of one leaf from its points (base frame, metres).
///
/// Fails with InvalidInput when fewer than 3 finite points are given, or when the thesis
/// fit is asked for an order outside 2..4 or for a leaf without horizontal extent. With no
/// stem and no anchor the root is the lowest end of the leaf's principal direction.
/// `rays` may be null (no tip recovery). Re-entrant.
Result<LeafSkeleton> fitLeafSkeleton(const std::vector<Eigen::Vector3f>& points_base,
                                     const LeafBaseHint& hint, const LeafSkeletonParams& params,
                                     const RaySamples* rays = nullptr);

/// Where a point lies relative to a skeleton: arc position of its nearest point on the
/// polyline and its offset from there.
struct SkeletonProjection {
  double arc_m = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< point minus the nearest polyline point
  std::size_t segment = 0;                           ///< index of the nearest segment
};

/// Projects `p` onto `polyline` (at least two points). Linear in the polyline size.
SkeletonProjection projectOntoSkeleton(const std::vector<Eigen::Vector3d>& polyline,
                                       const Eigen::Vector3d& p);

/// The point at arc length `arc_m` from the start of `polyline`, clamped to its ends.
Eigen::Vector3d pointAtArc(const std::vector<Eigen::Vector3d>& polyline, double arc_m);

/// Arc length of a polyline.
double polylineLength(const std::vector<Eigen::Vector3d>& polyline);

}  // namespace phenoarm::core
