// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/stem_trunk.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include <Eigen/Dense>

namespace phenoarm::core {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}


/// Least-squares line (centroid and principal direction, pointing up).
StemAxis fitLine(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& idx) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : idx) mean += pts[i].cast<double>();
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : idx) {
    const Eigen::Vector3d d = pts[i].cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  StemAxis axis;
  axis.direction = es.eigenvectors().col(2);
  if (axis.direction.z() < 0) axis.direction = -axis.direction;
  axis.point_base = mean;
  return axis;
}

/// Least-squares drift (dxy/dz) and xy at z = 0 of trace slices [from, to).
void fitDrift(const StemTrunk& t, std::size_t from, std::size_t to, Eigen::Vector2d& drift, Eigen::Vector2d& c0) {
  double sz = 0, szz = 0;
  Eigen::Vector2d sc = Eigen::Vector2d::Zero(), szc = Eigen::Vector2d::Zero();
  for (std::size_t j = from; j < to; ++j) {
    sz += t.z[j];
    szz += t.z[j] * t.z[j];
    sc += t.centre[j];
    szc += t.z[j] * t.centre[j];
  }
  const double m = static_cast<double>(to - from);
  const double det = m * szz - sz * sz;
  drift = det > 1e-12 ? Eigen::Vector2d((m * szc - sz * sc) / det) : Eigen::Vector2d::Zero();
  c0 = (sc - drift * sz) / m;
}

}  // namespace

Eigen::Vector2d StemTrunk::at(double zz) const {
  if (zz <= z.front()) return centre.front();
  if (zz >= z.back()) return centre.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(z.begin(), z.end(), zz) - z.begin());
  const double f = (zz - z[k - 1]) / (z[k] - z[k - 1]);
  return centre[k - 1] + f * (centre[k] - centre[k - 1]);
}

double StemTrunk::distance(const Eigen::Vector3f& p) const {
  return (p.head<2>().cast<double>() - at(p.z())).norm();
}

bool StemTrunk::contains(const Eigen::Vector3f& p, double slack) const {
  if (empty() || p.z() < z.front() - slack || p.z() > z.back() + slack) return false;
  return distance(p) <= radius;
}

bool fitStemCircle(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& idx, StemAxis& axis,
                   double fixed_radius) {
  if (idx.size() < 8) return false;
  const Eigen::Vector3d u = axis.direction.unitOrthogonal();
  const Eigen::Vector3d v = axis.direction.cross(u);
  std::vector<Eigen::Vector2d> q;
  for (std::size_t i : idx) {
    const Eigen::Vector3d d = pts[i].cast<double>() - axis.point_base;
    q.emplace_back(d.dot(u), d.dot(v));
  }
  // Algebraic (Kasa) start.
  Eigen::MatrixXd A(q.size(), 3);
  Eigen::VectorXd b(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    A.row(static_cast<Eigen::Index>(k)) << q[k].x(), q[k].y(), 1.0;
    b(static_cast<Eigen::Index>(k)) = q[k].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  Eigen::Vector2d c(0.5 * s(0), 0.5 * s(1));
  double r2 = s(2) + c.squaredNorm();
  if (!(r2 > 0)) return false;
  double r = std::sqrt(r2);
  if (fixed_radius > 0) {
    // Start behind the points' centroid by the radius, on the side away from... the points'
    // own centroid is the best guess without the camera positions.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& x : q) mean += x;
    c = mean / static_cast<double>(q.size());
    r = fixed_radius;
  }
  std::vector<char> keep(q.size(), 1);
  for (int round = 0; round < 3; ++round) {
    for (int it = 0; it < 10; ++it) {
      Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
      Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < q.size(); ++k) {
        if (!keep[k]) continue;
        const Eigen::Vector2d d = q[k] - c;
        const double n = d.norm();
        if (n < 1e-9) continue;
        const Eigen::Vector3d J(-d.x() / n, -d.y() / n, -1.0);
        JtJ += J * J.transpose();
        Jtr += J * (n - r);
      }
      Eigen::Vector3d step;
      if (fixed_radius > 0) {
        step.head<2>() = JtJ.topLeftCorner<2, 2>().ldlt().solve(-Jtr.head<2>());
        step(2) = 0;
      } else {
        step = JtJ.ldlt().solve(-Jtr);
      }
      if (!step.allFinite()) return false;
      c += step.head<2>();
      r += step(2);
      if (step.norm() < 1e-7) break;
    }
    std::vector<double> res;
    for (std::size_t k = 0; k < q.size(); ++k) res.push_back(std::abs((q[k] - c).norm() - r));
    const double cut = std::max(0.0015, 2.5 * 1.4826 * median(res));
    std::size_t kept = 0;
    for (std::size_t k = 0; k < q.size(); ++k) kept += keep[k] = res[k] <= cut;
    if (kept < 8) return false;
  }
  if (!(r >= 0.001 && r <= 0.02) || c.norm() > 0.01) return false;
  const double z = axis.point_base.z();
  axis.point_base += c.x() * u + c.y() * v;
  if (axis.direction.z() > 1e-6) axis.point_base = axis.pointAtHeight(z);
  axis.radius_m = r;
  return true;
}

std::optional<StemAxis> findStemAxis(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& candidates,
                                     double soil, const StemTrunkParams& p) {
  std::vector<std::size_t> cand;
  for (std::size_t i : candidates) {
    if (pts[i].z() <= soil + p.search_height_m) cand.push_back(i);
  }
  if (cand.size() < 10) return std::nullopt;
  std::mt19937 rng(static_cast<std::mt19937::result_type>(p.ransac_seed));
  const double cos_tilt = std::cos(p.max_tilt_rad);
  const double in2 = p.inlier_m * p.inlier_m;
  std::size_t best_score = 0;
  StemAxis best;
  for (int it = 0; it < p.ransac_iterations; ++it) {
    const Eigen::Vector3d a = pts[cand[rng() % cand.size()]].cast<double>();
    const Eigen::Vector3d b = pts[cand[rng() % cand.size()]].cast<double>();
    Eigen::Vector3d d = b - a;
    if (std::abs(d.z()) < 0.02) continue;
    d.normalize();
    if (std::abs(d.z()) < cos_tilt) continue;
    if (d.z() < 0) d = -d;
    std::size_t score = 0;
    for (std::size_t i : cand) {
      const Eigen::Vector3d w = pts[i].cast<double>() - a;
      if ((w - w.dot(d) * d).squaredNorm() <= in2) ++score;
    }
    if (score > best_score) {
      best_score = score;
      best.point_base = a;
      best.direction = d;
    }
  }
  if (best_score < 8) return std::nullopt;
  StemAxis axis = best;
  for (int round = 0; round < 3; ++round) {
    std::vector<std::size_t> in;
    for (std::size_t i : cand) {
      if (axis.distance(pts[i].cast<double>()) <= 1.5 * p.inlier_m) in.push_back(i);
    }
    if (in.size() < 8) break;
    const StemAxis refit = fitLine(pts, in);
    if (std::abs(refit.direction.z()) < cos_tilt) break;
    axis = refit;
  }
  if (axis.direction.z() > 1e-6) axis.point_base = axis.pointAtHeight(soil);
  std::vector<std::size_t> in;
  std::vector<double> dist;
  for (std::size_t i : cand) {
    const double d = axis.distance(pts[i].cast<double>());
    if (d <= 2.0 * p.inlier_m) {
      in.push_back(i);
      dist.push_back(d);
    }
  }
  if (!fitStemCircle(pts, in, axis)) axis.radius_m = median(dist);
  axis.radius_m = std::max(axis.radius_m, p.min_radius_m);
  return axis;
}

StemTrunk traceStemTrunk(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& candidates,
                         const StemAxis& axis, const StemTrunkParams& p) {
  StemTrunk t;
  t.radius = axis.radius_m + p.margin_m;
  std::vector<double> zs;
  for (std::size_t i : candidates) {
    if (axis.distance(pts[i].cast<double>()) <= t.radius) zs.push_back(pts[i].z());
  }
  std::sort(zs.begin(), zs.end());
  if (zs.empty()) return t;
  // One slice per step from the lowest point on the axis while points keep coming.
  const double h = p.slice_m;
  std::size_t k = 0;
  double last = zs.front();
  for (double z = zs.front(); k < zs.size() && z - last <= p.max_gap_m; z += h) {
    std::size_t n = 0;
    for (; k < zs.size() && zs[k] < z + h; ++k) ++n;
    if (n == 0) continue;
    last = z + 0.5 * h;
    t.z.push_back(last);
    t.centre.push_back(axis.pointAtHeight(last).head<2>());
  }
  return t;
}

std::optional<StemAxis> fitStemAxis(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& stem,
                                    const StemTrunk& trunk, double z0, double z1, double soil,
                                    const StemTrunkParams& p) {
  // The trunk follows the RANSAC line through the stem and the whorl's base, which stands
  // near-coaxial on it: a line through the stem's points alone, often only its upper half
  // above the pot rim, is noisier (benchmark: 0.4 points worse stem height median).
  std::size_t from = trunk.z.size(), to = 0;
  for (std::size_t k = 0; k < trunk.z.size(); ++k) {
    if (trunk.z[k] >= z0 && trunk.z[k] <= z1) {
      from = std::min(from, k);
      to = k + 1;
    }
  }
  if (to < from + 2) return std::nullopt;
  Eigen::Vector2d drift, c0;
  fitDrift(trunk, from, to, drift, c0);
  if (to - from < 4 || drift.norm() > std::tan(p.max_tilt_rad)) {
    drift.setZero();
    c0 = Eigen::Vector2d::Zero();
    for (std::size_t k = from; k < to; ++k) c0 += trunk.centre[k];
    c0 /= static_cast<double>(to - from);
  }
  std::optional<StemAxis> axis = StemAxis{};
  axis->direction = Eigen::Vector3d(drift.x(), drift.y(), 1.0).normalized();
  axis->point_base = Eigen::Vector3d(c0.x(), c0.y(), 0.0);
  std::vector<std::size_t> in;
  for (std::size_t i : stem) {
    if (pts[i].z() >= z0 && pts[i].z() <= z1) in.push_back(i);
  }
  axis->point_base = axis->pointAtHeight(soil);
  const double width = std::max(0.0, stemWidthFromSlices(pts, stem, trunk, z0, z1, p.slice_m) - p.width_bias_m);
  axis->radius_m = std::max(0.5 * width, p.min_radius_m);
  if (width > 0) fitStemCircle(pts, in.size() >= 8 ? in : stem, *axis, axis->radius_m);
  return axis;
}

double stemWidthFromSlices(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& column,
                           const StemTrunk& trunk, double z0, double z1, double slice_m) {
  if (trunk.empty() || z1 <= z0) return 0;
  const int bins = static_cast<int>((z1 - z0) / slice_m) + 1;
  std::vector<std::vector<Eigen::Vector2f>> slices(static_cast<std::size_t>(bins));
  for (std::size_t i : column) {
    const double z = pts[i].z();
    if (z < z0 || z > z1) continue;
    slices[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((z - z0) / slice_m)))].push_back(pts[i].head<2>());
  }
  std::vector<double> widths;
  for (const auto& sl : slices) {
    if (sl.size() < 2) continue;
    float w = 0;
    for (std::size_t a = 0; a < sl.size(); ++a) {
      for (std::size_t b = a + 1; b < sl.size(); ++b) w = std::max(w, (sl[a] - sl[b]).norm());
    }
    widths.push_back(w);
  }
  return widths.size() >= 3 ? median(widths) : 0;
}

}  // namespace phenoarm::core
