// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/view_registration.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include <Eigen/Dense>

#include "core/point_grid.h"

namespace phenoarm::core {
namespace {

constexpr std::size_t kMinNormalNeighbours = 5;
/// Pairs whose normals differ more than this are different surfaces.
constexpr double kMaxNormalAngleRad = 0.6;  // about 35 degrees
/// The pair gate never narrows below this: narrower, the pairs on a surface still tilted by
/// the error would be cut away and the error frozen in.
constexpr double kMinTrimM = 0.005;
/// Floor of the residual sigma that scales the pose prior, so that noise-free fixtures are
/// not held back by it.
constexpr double kMinSigmaM = 0.0005;
/// A correction may shrink the view's overlap by at most this fraction: a good alignment
/// moves some points out of the 2 cm cap as others come in.
constexpr double kMinOverlapKept = 0.97;

/// Cell of the search grids: about the distance between neighbouring SR4000 pixels at
/// 0.8 m (3.6 mm) and the range noise, so a nearest-point query mostly ends in the first
/// shell of cells.
constexpr float kGridCellM = 0.005f;

/// One view's confident points with unit normals (least-spread direction of the neighbours
/// within the normal radius; zero where there are too few) and the sample ICP works on.
struct ViewSet {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3d> normals;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<std::size_t> sample;  ///< the points that are aligned and measured
};

/// splitmix64's finaliser: a well-spread hash of an index.
std::uint64_t mixIndex(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

ViewSet viewSet(const MergedCloud& cloud, int view, const IcpParams& params) {
  const double normal_radius = params.normal_radius_m;
  const float min_confidence = params.min_confidence;
  ViewSet set;
  const bool use_confidence =
      cloud.confidence.size() == cloud.points_base.size() && min_confidence > 0;
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i) {
    if (use_confidence && cloud.confidence[i] < min_confidence) continue;
    if (cloud.view_index[i] == view && cloud.points_base[i].allFinite()) {
      set.points.push_back(cloud.points_base[i]);
      set.centroid += set.points.back().cast<double>();
    }
  }
  if (!set.points.empty()) set.centroid /= static_cast<double>(set.points.size());
  const PointGrid grid(set.points, kGridCellM);
  set.normals.assign(set.points.size(), Eigen::Vector3d::Zero());
  std::vector<int> near;
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    grid.within(set.points[i], static_cast<float>(normal_radius), near);
    if (near.size() < kMinNormalNeighbours) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : near) mean += set.points[static_cast<std::size_t>(j)].cast<double>();
    mean /= static_cast<double>(near.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j : near) {
      const Eigen::Vector3d d = set.points[static_cast<std::size_t>(j)].cast<double>() - mean;
      cov += d * d.transpose();
    }
    set.normals[i] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  }
  // A hashed rather than strided sample: a stride can alias with the image rows or with the
  // order in which a fixture was built and keep one surface only.
  const std::size_t keep = std::max<std::size_t>(params.max_icp_points, 1);
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    if (set.points.size() <= keep || mixIndex(i) % set.points.size() < keep)
      set.sample.push_back(i);
  }
  return set;
}

struct Overlap {
  double median_m = 0.0;
  std::vector<double> distances;  ///< nearest-neighbour distances below the cap
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

Overlap overlap(const ViewSet& view, const Pose& T, const PointGrid& ref_grid, double cap) {
  Overlap o;
  const Eigen::Affine3f Tf = T.cast<float>();
  for (std::size_t i : view.sample) {
    float sq = 0;
    if (ref_grid.nearest(Tf * view.points[i], static_cast<float>(cap), sq) >= 0)
      o.distances.push_back(std::sqrt(static_cast<double>(sq)));
  }
  o.median_m = median(o.distances);
  return o;
}

/// ICP of `view` against the reference; fills T_icp, iterations, converged, fitness, rmse.
/// Pairs are the nearest reference point within max_correspondence_m whose normal agrees
/// with the view point's (so the far side of a stem is not pulled onto its near side),
/// trimmed at 3 robust sigma of the residuals of that iteration (never below kMinTrimM).
void runIcp(const ViewSet& view, const ViewSet& ref, const PointGrid& ref_grid,
            const IcpParams& params, ViewCorrection& out) {
  const bool to_plane = params.method == IcpMethod::PointToPlane;
  const double min_cos = std::cos(kMaxNormalAngleRad);
  // Increments are solved about the reference's centroid, so rotation and translation are
  // not coupled through the 0.8 m lever arm to the base origin.
  const Eigen::Vector3d c = ref.centroid;
  Pose T = Pose::Identity();
  struct Pair {
    Eigen::Vector3d q, t, n;
    double r;
  };
  std::vector<Pair> pairs;
  std::vector<double> abs_r;
  std::size_t used = 0;
  double sum_sq = 0;
  const std::size_t sampled = view.sample.size();
  // The search radius shrinks to the last iteration's gate: pairs beyond it would be
  // trimmed anyway, and a shorter search is a cheaper one.
  double gate = params.max_correspondence_m;
  for (int it = 0; it < params.max_iterations; ++it) {
    pairs.clear();
    abs_r.clear();
    for (std::size_t i : view.sample) {
      const Eigen::Vector3d q = T * view.points[i].cast<double>();
      float sq = 0;
      const int j = ref_grid.nearest(q.cast<float>(), static_cast<float>(gate), sq);
      if (j < 0) continue;
      const Eigen::Vector3d& n = ref.normals[static_cast<std::size_t>(j)];
      const Eigen::Vector3d ns = T.linear() * view.normals[i];
      if (n.isZero() || ns.isZero() || std::abs(ns.dot(n)) < min_cos) continue;
      const Eigen::Vector3d t = ref.points[static_cast<std::size_t>(j)].cast<double>();
      const double r = to_plane ? (q - t).dot(n) : std::sqrt(static_cast<double>(sq));
      pairs.push_back({q, t, n, r});
      abs_r.push_back(std::abs(r));
    }
    if (pairs.size() < std::min(params.min_overlap_points, sampled)) break;
    const double trim = std::max(kMinTrimM, 3.0 * 1.4826 * median(abs_r));
    gate = std::min(params.max_correspondence_m, std::max(trim, 2.0 * kMinTrimM));
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(pairs.size())),
        dst(3, static_cast<Eigen::Index>(pairs.size()));
    used = 0;
    sum_sq = 0;
    for (const Pair& pair : pairs) {
      if (std::abs(pair.r) > trim) continue;
      if (to_plane) {
        Eigen::Matrix<double, 6, 1> J;
        J << (pair.q - c).cross(pair.n), pair.n;
        A += J * J.transpose();
        b -= J * pair.r;
      } else {
        src.col(static_cast<Eigen::Index>(used)) = pair.q;
        dst.col(static_cast<Eigen::Index>(used)) = pair.t;
      }
      sum_sq += pair.r * pair.r;
      ++used;
    }
    if (used < std::min(params.min_overlap_points, sampled)) break;
    Pose step = Pose::Identity();
    if (to_plane) {
      // The arm's pose is the prior (MAP rather than plain least squares): it holds the
      // directions the overlap cannot fix, such as a turn about the axis of a round pot.
      const double sigma2 = std::max(sum_sq / static_cast<double>(used), kMinSigmaM * kMinSigmaM);
      const Eigen::AngleAxisd turned(T.linear());
      Eigen::Matrix<double, 6, 1> acc;
      acc << turned.angle() * turned.axis(), T * c - c;
      Eigen::Matrix<double, 6, 1> prior;
      prior << Eigen::Vector3d::Constant(sigma2 /
                                         (params.prior_rotation_rad * params.prior_rotation_rad)),
          Eigen::Vector3d::Constant(sigma2 /
                                    (params.prior_translation_m * params.prior_translation_m));
      A += prior.asDiagonal();
      b -= prior.cwiseProduct(acc);
      const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
      if (!x.allFinite()) break;
      const double angle = x.head<3>().norm();
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      if (angle > 0) R = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
      step.linear() = R;
      step.translation() = c + x.tail<3>() - R * c;
    } else {
      const auto n = static_cast<Eigen::Index>(used);
      step.matrix() = Eigen::umeyama(src.leftCols(n), dst.leftCols(n), false);
    }
    T = step * T;
    out.iterations = it + 1;
    const double moved_angle = Eigen::AngleAxisd(step.linear()).angle();
    const double moved = (step * c - c).norm();
    if (moved < params.convergence_translation_m && moved_angle < params.convergence_rotation_rad) {
      out.converged = true;
      break;
    }
  }
  out.T_icp = T;
  out.fitness = sampled == 0 ? 0.0 : static_cast<double>(used) / static_cast<double>(sampled);
  out.rmse_m = used > 0 ? std::sqrt(sum_sq / static_cast<double>(used)) : 0.0;
}

}  // namespace

MergedCloud applyViewCorrections(const MergedCloud& cloud, const std::vector<Pose>& corrections) {
  MergedCloud out = cloud;
  for (std::size_t i = 0; i < out.points_base.size() && i < out.view_index.size(); ++i) {
    const std::size_t v = out.view_index[i];
    if (v < corrections.size())
      out.points_base[i] = corrections[v].cast<float>() * out.points_base[i];
  }
  return out;
}

IcpResult refineViewsIcp(const MergedCloud& cloud, const IcpParams& params) {
  IcpResult result;
  result.cloud = cloud;
  if (cloud.view_index.size() != cloud.points_base.size()) {
    if (!cloud.points_base.empty())
      result.warnings.push_back("icp: the cloud has no view indices; nothing aligned");
    return result;
  }
  const std::set<int> present(cloud.view_index.begin(), cloud.view_index.end());
  result.corrections.assign(present.empty() ? 0 : static_cast<std::size_t>(*present.rbegin()) + 1,
                            Pose::Identity());
  if (present.size() < 2) {
    result.warnings.push_back("icp: fewer than two views with points; nothing aligned");
    return result;
  }
  int reference = params.reference_view;
  if (reference < 0)
    reference = *std::next(present.begin(), static_cast<std::ptrdiff_t>(present.size() / 2));
  result.reference_view = reference;
  if (!present.count(reference)) {
    result.warnings.push_back("icp: reference view " + std::to_string(reference) +
                              " has no points; nothing aligned");
    return result;
  }

  const double cap = params.max_correspondence_m;
  const ViewSet ref = viewSet(cloud, reference, params);
  const PointGrid ref_grid(ref.points, kGridCellM);
  std::vector<double> pooled_before, pooled_after;
  for (int v : present) {
    if (v == reference) continue;
    ViewCorrection vc;
    vc.view = v;
    const ViewSet view = viewSet(cloud, v, params);
    const Overlap before = overlap(view, Pose::Identity(), ref_grid, cap);
    vc.metric_before_m = vc.metric_after_m = before.median_m;
    vc.overlap_before = vc.overlap_after = before.distances.size();
    pooled_before.insert(pooled_before.end(), before.distances.begin(), before.distances.end());
    const std::vector<double>* kept = &before.distances;
    Overlap after;
    if (before.distances.size() < params.min_overlap_points) {
      result.warnings.push_back(
          "icp: view " + std::to_string(v) + " overlaps the reference in only " +
          std::to_string(before.distances.size()) + " points; left as the arm placed it");
    } else {
      runIcp(view, ref, ref_grid, params, vc);
      after = overlap(view, vc.T_icp, ref_grid, cap);
      vc.metric_after_m = after.median_m;
      vc.overlap_after = after.distances.size();
      const double angle = Eigen::AngleAxisd(vc.T_icp.linear()).angle();
      const double shift = (vc.T_icp * view.centroid - view.centroid).norm();
      const bool plausible = angle <= params.max_correction_rotation_rad &&
                             shift <= params.max_correction_translation_m;
      if (!plausible) {
        result.warnings.push_back("icp: view " + std::to_string(v) +
                                  " would move implausibly far; left as the arm placed it");
      }
      vc.accepted =
          plausible &&
          static_cast<double>(vc.overlap_after) >=
              kMinOverlapKept * static_cast<double>(vc.overlap_before) &&
          vc.metric_after_m < (1.0 - params.min_relative_improvement) * vc.metric_before_m;
      if (vc.accepted) {
        vc.T_refined_original = vc.T_icp;
        kept = &after.distances;
      }
    }
    pooled_after.insert(pooled_after.end(), kept->begin(), kept->end());
    result.views.push_back(vc);
  }
  result.metric_before_m = median(pooled_before);
  result.metric_after_m = median(pooled_after);
  if (result.metric_after_m > result.metric_before_m) {
    // Each accepted view improved on its own, yet the pooled median got worse (overlaps of
    // different sizes): keep the arm poses rather than argue.
    for (auto& vc : result.views) {
      vc.accepted = false;
      vc.T_refined_original = Pose::Identity();
    }
    result.metric_after_m = result.metric_before_m;
    result.warnings.push_back(
        "icp: the corrections did not improve the merged overlap; arm poses kept");
  }
  for (const auto& vc : result.views)
    result.corrections[static_cast<std::size_t>(vc.view)] = vc.T_refined_original;
  result.cloud = applyViewCorrections(cloud, result.corrections);
  return result;
}

}  // namespace phenoarm::core
