// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/plant_traits_measure.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <Eigen/Dense>

#include "core/types.h"

namespace phenoarm::core {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Width of a blade cross-section from its samples' positions across it (sorted): the
/// 10th to 90th percentile range of samples spread evenly over the width is 0.8 of it, and
/// unlike the full range it ignores the few edge samples a mixed pixel placed outside.
double spanEstimate(const std::vector<double>& u) {
  if (u.size() < 8) return u.back() - u.front();
  const auto at = [&](double f) {
    return u[static_cast<std::size_t>(f * static_cast<double>(u.size() - 1) + 0.5)];
  };
  constexpr double lo = 0.1, sc = 0.8;
  return (at(1 - lo) - at(lo)) / sc;
}

/// Width profile along the skeleton: in each slice, the extent of the points across the
/// skeleton, measured horizontally at right angles to it. A maize blade's width lies about
/// level (its midrib arches in a vertical plane), while the ToF's range noise and the views'
/// misregistration spread a narrow blade's points along the view rays: the points' main
/// lateral direction (kept where the skeleton is steeper than kMaxLevelAcrossElevation, so
/// level has no meaning) is then often the noise, not the blade. bench-pipeline --plants 320
/// (seeds 1000+ / 20000+): leaf width error mean 48.9 / 46.9 % with the main direction,
/// 31.0 / 31.6 % horizontal (median 16.4 / 15.8 against 16.5 / 16.2 %), area mean 45.4 /
/// 44.7 against 36.2 / 36.3 %.
constexpr double kMaxLevelAcrossElevation = 1.27;  // 73 deg: steeper, the whorl's upright part

struct WidthProfile {
  double max_width = 0;
  double area = 0;
};

/// The widths of the slices that saw too few points to measure (0), for the area: between
/// seen slices linearly interpolated, before the first held at its width (the blade is wide
/// at the collar), after the last tapered linearly to zero at the skeleton's end (the tip).
/// Without it the area counted unseen stretches as no leaf: bench-pipeline --plants 320
/// (seeds 1000+ / 20000+), leaf area error median 27.7 / 27.0 -> 21.9 / 21.6 %, mean 36.2 /
/// 36.3 -> 35.2 / 34.7 %.
std::vector<double> fillUnseenSlices(const std::vector<double>& w) {
  const int bins = static_cast<int>(w.size());
  int first = -1, last = -1;
  for (int b = 0; b < bins; ++b) {
    if (w[b] <= 0) continue;
    if (first < 0) first = b;
    last = b;
  }
  std::vector<double> out = w;
  if (first < 0) return out;
  for (int b = 0; b < first; ++b) out[b] = w[first];
  for (int b = first + 1, prev = first; b <= last; ++b) {
    if (w[b] <= 0) continue;
    for (int k = prev + 1; k < b; ++k)
      out[k] = w[prev] + (w[b] - w[prev]) * (k - prev) / (b - prev);
    prev = b;
  }
  for (int b = last + 1; b < bins; ++b) out[b] = w[last] * (bins - b - 0.5) / (bins - last);
  return out;
}

WidthProfile widthProfile(const std::vector<Eigen::Vector3d>& pts,
                          const std::vector<Eigen::Vector3d>& skel, double length, double slice,
                          double edge_allowance, double width_from_fraction) {
  const int bins = std::max(1, static_cast<int>(std::ceil(length / slice)));
  std::vector<std::vector<Eigen::Vector3d>> offsets(bins);
  for (const Eigen::Vector3d& p : pts) {
    const SkeletonProjection pr = projectOntoSkeleton(skel, p);
    const int b = std::clamp(static_cast<int>(pr.arc_m / slice), 0, bins - 1);
    offsets[b].push_back(pr.offset);
  }
  WidthProfile prof;
  std::vector<double> w(bins, 0.0);
  for (int b = 0; b < bins; ++b) {
    if (offsets[b].size() < 3) continue;
    const Eigen::Vector3d tangent = pointAtArc(skel, (b + 1) * slice) - pointAtArc(skel, b * slice);
    Eigen::Vector3d across = tangent.cross(Eigen::Vector3d::UnitZ());
    if (across.norm() > std::cos(kMaxLevelAcrossElevation) * tangent.norm()) {
      across.normalize();
    } else {  // too steep for "level": the points' main lateral direction
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& o : offsets[b]) cov += o * o.transpose();
      across = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
    }
    std::vector<double> u;
    for (const auto& o : offsets[b]) u.push_back(o.dot(across));
    std::sort(u.begin(), u.end());
    w[b] = spanEstimate(u) + edge_allowance;
  }
  const std::vector<double> area_width = fillUnseenSlices(w);
  // Widest slice after a 3-slice median, so one stray point does not set the width; from
  // width_from_fraction of the length on, unless nothing was measured there.
  double widest_beyond = 0, widest = 0;
  for (int b = 0; b < bins; ++b) {
    double a = w[std::max(0, b - 1)], c = w[b], d = w[std::min(bins - 1, b + 1)];
    const double m = std::max(std::min(a, c), std::min(std::max(a, c), d));
    widest = std::max(widest, m);
    if ((b + 0.5) * slice >= width_from_fraction * length)
      widest_beyond = std::max(widest_beyond, m);
  }
  prof.max_width = widest_beyond > 0 ? widest_beyond : widest;
  // No slice is wider than the blade's widest part: the widened base slices count at most
  // that (bench-pipeline --plants 320, seeds 1000+ / 20000+: leaf area error mean 36.2 / 36.3
  // -> 32.4 / 32.7 %, median 19.4 / 19.9 -> 19.6 / 20.0 %).
  for (int b = 0; b < bins; ++b) {
    const double seg = std::min(slice, length - b * slice);
    prof.area += std::min(area_width[b], prof.max_width) * seg;
  }
  return prof;
}

std::optional<Eigen::Vector3d> surfaceNormal(const std::vector<Eigen::Vector3d>& pts,
                                             const Eigen::Vector3d& at, double radius,
                                             bool rolled) {
  std::vector<Eigen::Vector3d> near;
  for (const auto& p : pts) {
    if ((p - at).norm() <= radius) near.push_back(p);
  }
  if (near.size() < 5) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : near) mean += p;
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : near) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  // A flat patch: the smallest spread must be clearly below the others. A rolled leaf (the
  // whorl) is a curved strip whose ratio sits near this bound whichever way it is seen; its
  // least-spread direction still faces the broad side of the roll, the side to image, and
  // points sideways, as the leaf stands upright.
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (rolled) {
    n.z() = 0;
    if (n.norm() < 0.1) return std::nullopt;
    return n.normalized();
  }
  if (es.eigenvalues()(0) > 0.5 * es.eigenvalues()(1)) return std::nullopt;
  if (n.z() < 0) n = -n;
  return n;
}

/// Geometric circle fit (Gauss-Newton from the algebraic fit) of points projected along the
/// axis; returns the radius, or 0 when degenerate.
double circleFitRadius(const std::vector<Eigen::Vector3d>& pts, const StemAxis& axis) {
  if (pts.size() < 8) return 0;
  const Eigen::Vector3d u = axis.direction.unitOrthogonal();
  const Eigen::Vector3d v = axis.direction.cross(u);
  std::vector<Eigen::Vector2d> q;
  for (const auto& p : pts)
    q.emplace_back((p - axis.point_base).dot(u), (p - axis.point_base).dot(v));
  Eigen::MatrixXd A(q.size(), 3);
  Eigen::VectorXd b(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    A.row(static_cast<Eigen::Index>(k)) << q[k].x(), q[k].y(), 1.0;
    b(static_cast<Eigen::Index>(k)) = q[k].squaredNorm();
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
  Eigen::Vector2d centre(0.5 * c(0), 0.5 * c(1));
  double r = std::sqrt(std::max(0.0, c(2) + centre.squaredNorm()));
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : q) {
      const Eigen::Vector2d d = p - centre;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Eigen::Vector3d J(-d.x() / n, -d.y() / n, -1.0);
      const double res = n - r;
      JtJ += J * J.transpose();
      Jtr += J * res;
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    centre += step.head<2>();
    r += step(2);
    if (step.norm() < 1e-7) break;
  }
  return r > 0 && r < 0.05 ? r : 0;
}

/// Samples of view `v` whose rays may pass within `reach` of the axis: a cheap test without
/// square roots (such a ray leaves the plane through the camera and the axis at most
/// reach / (axis distance - reach) in angle), which most of an image's pixels fail.
std::vector<std::size_t> raysNearAxis(const MergedCloud& cloud, std::size_t v,
                                      const Eigen::Vector3d& o, const StemAxis& axis,
                                      double reach) {
  std::vector<std::size_t> near;
  const Eigen::Vector3d to_axis = axis.point_base - o;
  const double axis_distance = (to_axis - to_axis.dot(axis.direction) * axis.direction).norm();
  if (axis_distance <= 2 * reach) return near;
  const Eigen::Vector3d plane_normal = to_axis.cross(axis.direction).normalized();
  const double max_sine = 1.1 * reach / (axis_distance - reach);
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i) {
    if (cloud.view_index[i] != v) continue;
    const Eigen::Vector3d dq = cloud.points_base[i].cast<double>() - o;
    const double across = plane_normal.dot(dq);
    if (across * across <= max_sine * max_sine * dq.squaredNorm()) near.push_back(i);
  }
  return near;
}

/// Angular pixel pitch among `samples` (indices in image order): median angle between the
/// rays of horizontally adjacent pixels that both returned a point; 0 when none are.
double pixelPitch(const MergedCloud& cloud, const std::vector<std::size_t>& samples,
                  const Eigen::Vector3d& o) {
  std::vector<double> angles;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const std::size_t i = samples[k], j = samples[k + 1];
    if (cloud.pixel_index[j] != cloud.pixel_index[i] + 1) continue;
    const Eigen::Vector3d a = (cloud.points_base[i].cast<double>() - o).normalized();
    const Eigen::Vector3d b = (cloud.points_base[j].cast<double>() - o).normalized();
    angles.push_back(std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
  }
  return median(angles);
}

/// Silhouette diameter (see StemDiameterMethod::Silhouette) over the axial band [z0, z1].
std::optional<double> silhouetteDiameter(const MergedCloud& cloud, const StemLeafSegmentation& seg,
                                         const std::vector<Eigen::Vector3d>& origins, double z0,
                                         double z1, float min_conf) {
  if (cloud.pixel_index.size() != cloud.points_base.size() || !seg.stem) return std::nullopt;
  const StemAxis& axis = *seg.stem;
  const bool has_conf = cloud.confidence.size() == cloud.points_base.size();
  std::vector<double> per_view;
  for (std::size_t v = 0; v < origins.size(); ++v) {
    const Eigen::Vector3d o = origins[v];
    // Candidates within a generous reach (the pixel size is not known yet).
    const std::vector<std::size_t> near = raysNearAxis(cloud, v, o, axis, axis.radius_m + 0.02);
    const double pitch = pixelPitch(cloud, near, o);
    if (!(pitch > 0)) continue;
    const double axis_range = (axis.pointAtHeight(0.5 * (z0 + z1)) - o).norm();
    const double p = axis_range * pitch;
    const double reach = axis.radius_m + 0.5 * p + 0.002;
    std::map<int, double> rows;  // axial row -> summed pixel area
    for (std::size_t i : near) {
      const Eigen::Vector3d q = cloud.points_base[i].cast<double>();
      const double range = (q - o).norm();
      const Eigen::Vector3d u = (q - o) / range;
      // Closest approach of the pixel's ray to the axis line.
      const Eigen::Vector3d w = o - axis.point_base;
      const double b = u.dot(axis.direction), d = u.dot(w), e = axis.direction.dot(w);
      const double denom = 1.0 - b * b;
      if (denom < 1e-6) continue;
      const double l = (b * e - d) / denom;
      const double s = (e - b * d) / denom;
      const Eigen::Vector3d on_ray = o + l * u, on_axis = axis.point_base + s * axis.direction;
      if ((on_ray - on_axis).norm() > reach || on_axis.z() < z0 || on_axis.z() > z1) continue;
      const bool trusted = !has_conf || cloud.confidence[i] >= min_conf;
      // On the stem when trusted; a mixed pixel reads farther than the stem, never nearer.
      const bool on_stem = trusted ? std::abs(range - l) <= axis.radius_m + 0.006
                                   : range >= l - axis.radius_m - 0.006;
      if (!on_stem) continue;
      rows[static_cast<int>(std::floor(s / p))] += p * p;
    }
    if (rows.size() < 3) continue;
    double area = 0;
    for (const auto& [row, a] : rows) area += a;
    per_view.push_back(area / (static_cast<double>(rows.size()) * p));
  }
  if (per_view.empty()) return std::nullopt;
  return median(per_view);
}

}  // namespace

std::vector<Eigen::Vector3d> viewOrigins(const SessionManifest& manifest) {
  std::vector<Eigen::Vector3d> origins;
  for (const ViewRecord& v : manifest.views) {
    origins.push_back((v.T_base_flange * manifest.calibration.T_flange_tof).translation());
  }
  return origins;
}

PlantTraits measurePlantTraits(const MergedCloud& cloud, const StemLeafSegmentation& seg,
                               const std::vector<Eigen::Vector3d>& view_origins_base,
                               const TraitsParams& params, const MergedCloud* view_samples) {
  PlantTraits traits;
  traits.soil_height_m = seg.soil_height_m;
  traits.warnings = seg.warnings;
  const std::vector<Eigen::Vector3f>& pts = cloud.points_base;
  if (seg.labels.size() != pts.size()) {
    traits.warnings.push_back(
        "traits: the segmentation does not belong to this cloud; nothing measured");
    return traits;
  }
  const bool has_conf = cloud.confidence.size() == pts.size();
  const bool has_views = cloud.view_index.size() == pts.size() && !view_origins_base.empty();

  RaySamples rays;
  if (has_conf && has_views) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (cloud.confidence[i] >= params.min_confidence || !pts[i].allFinite()) continue;
      if (cloud.view_index[i] >= view_origins_base.size()) continue;
      rays.points_base.push_back(pts[i]);
      rays.origins_base.push_back(view_origins_base[cloud.view_index[i]].cast<float>());
      rays.view_index.push_back(cloud.view_index[i]);
    }
  }

  double top = -1e9;
  for (const SegmentedLeaf& leaf : seg.leaves) {
    LeafTraits lt;
    lt.index = leaf.index;
    lt.points = leaf.points.size();
    lt.whorl = leaf.whorl;
    std::vector<Eigen::Vector3f> lp;
    std::vector<Eigen::Vector3d> lpd;
    for (std::size_t i : leaf.points) {
      lp.push_back(pts[i]);
      lpd.push_back(pts[i].cast<double>());
      top = std::max(top, static_cast<double>(pts[i].z()));
    }
    LeafBaseHint hint;
    if (leaf.whorl && seg.stem && seg.stem_top_z) {
      hint.anchor_base =
          seg.stem->pointAtHeight(*seg.stem_top_z + params.whorl_base_above_collar_m);
    } else {
      hint.stem = seg.stem;
    }
    const RaySamples* ray_ptr = rays.points_base.empty() ? nullptr : &rays;
    LeafSkeletonParams skeleton_params = params.skeleton;
    if (leaf.whorl) skeleton_params.tip_allowance_m = params.whorl_tip_allowance_m;
    // Reuse the midrib the segmentation traced when it traced it the same way.
    Result<LeafSkeleton> skel = makeError(ErrorCode::InvalidInput, "not traced");
    if (leaf.midrib_base.size() >= 2 && !hint.anchor_base &&
        params.skeleton.method == SkeletonMethod::Geodesic) {
      LeafMidrib midrib;
      midrib.polyline_base = leaf.midrib_base;
      midrib.points_used = leaf.points.size();
      skel = completeLeafSkeleton(midrib, hint, skeleton_params, ray_ptr);
    } else {
      skel = fitLeafSkeleton(lp, hint, skeleton_params, ray_ptr);
    }
    if (!skel) {
      traits.warnings.push_back("leaf " + std::to_string(leaf.index) + ": no skeleton (" +
                                skel.error().message +
                                "); its length, width, area and angles are null");
      lt.base_base = leaf.base_base;
      traits.leaves.push_back(std::move(lt));
      continue;
    }
    const std::vector<Eigen::Vector3d>& poly = skel->polyline_base;
    lt.skeleton_base = poly;
    lt.length_m = skel->length_m;
    lt.base_base = poly.front();
    lt.tip_base = poly.back();
    lt.center_base = pointAtArc(poly, 0.5 * skel->length_m);
    top = std::max(top, lt.tip_base.z());
    const Eigen::Vector3d chord = lt.tip_base - lt.base_base;
    lt.inclination_rad = std::atan2(chord.z(), chord.head<2>().norm());
    lt.azimuth_rad = std::atan2(chord.y(), chord.x());
    std::vector<Eigen::Vector3d> clear_of_soil;
    for (const Eigen::Vector3d& q : lpd) {
      if (q.z() >= seg.soil_height_m + params.width_soil_clearance_m) clear_of_soil.push_back(q);
    }
    const WidthProfile prof = widthProfile(clear_of_soil.empty() ? lpd : clear_of_soil, poly, skel->length_m,
                                           params.width_slice_m, params.width_edge_allowance_m,
                                           params.width_from_fraction);
    if (prof.max_width > 0) {
      lt.width_m = prof.max_width;
      lt.area_m2 = prof.area;
    } else {
      traits.warnings.push_back("leaf " + std::to_string(leaf.index) +
                                ": too few points across the blade; width and area are null");
    }
    lt.center_normal_base = surfaceNormal(lpd, lt.center_base, params.normal_radius_m, leaf.whorl);
    if (!lt.center_normal_base) {
      traits.warnings.push_back("leaf " + std::to_string(leaf.index) +
                                ": no flat patch at the centre; normal is null");
    }
    traits.leaves.push_back(std::move(lt));
  }
  traits.leaf_count = static_cast<int>(traits.leaves.size());

  const double soil = seg.soil_height_m;
  for (std::size_t i : seg.stem_points) top = std::max(top, static_cast<double>(pts[i].z()));
  if (top > soil) {
    traits.plant_height_m = top - soil;
  } else {
    traits.warnings.push_back("plant height: no plant point above the soil; null");
  }
  if (!seg.stem || !seg.stem_top_z) {
    traits.warnings.push_back("stem: not found; stem height and diameter are null");
    return traits;
  }
  traits.stem_height_m = *seg.stem_top_z - soil;

  // Diameter around mid-height, over the visible stem in that band.
  const double h = *seg.stem_top_z - soil;
  const double mid = soil + 0.5 * h;
  double z0 = mid - 0.5 * params.diameter_band_fraction * h,
         z1 = mid + 0.5 * params.diameter_band_fraction * h;
  std::vector<Eigen::Vector3d> band;
  for (std::size_t i : seg.stem_points) {
    if (pts[i].z() >= z0 && pts[i].z() <= z1) band.push_back(pts[i].cast<double>());
  }
  if (band.size() < 8) {
    // The pot rim hides the lowest stem: widen to all of the stem below the top collar.
    z0 = soil;
    z1 = *seg.stem_top_z - 0.005;
    band.clear();
    for (std::size_t i : seg.stem_points) {
      if (pts[i].z() <= z1) band.push_back(pts[i].cast<double>());
    }
  }
  if (const double r = circleFitRadius(band, *seg.stem); r > 0)
    traits.stem_diameter_cylinder_m = 2 * r;
  if (has_views)
    traits.stem_diameter_silhouette_m =
        silhouetteDiameter(view_samples ? *view_samples : cloud, seg, view_origins_base, z0, z1,
                           params.min_confidence);
  traits.stem_diameter_m = params.diameter_method == StemDiameterMethod::Silhouette
                               ? traits.stem_diameter_silhouette_m
                               : traits.stem_diameter_cylinder_m;
  if (!traits.stem_diameter_m) {
    traits.warnings.push_back("stem diameter: too few stem samples for the chosen method; null");
  }
  return traits;
}

}  // namespace phenoarm::core
