// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "core/geodesic_distance.h"

namespace phenoarm::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Unit principal direction of a point set (largest eigenvector of its covariance).
Eigen::Vector3d principalDirection(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  return es.eigenvectors().col(2);
}

/// Distance of each point from the base hint: the root is where this is smallest.
std::vector<double> rootDistances(const std::vector<Eigen::Vector3d>& pts, const LeafBaseHint& hint) {
  std::vector<double> d(pts.size());
  if (hint.root_base) {
    for (std::size_t i = 0; i < pts.size(); ++i) d[i] = (pts[i] - *hint.root_base).norm();
  } else if (hint.anchor_base) {
    for (std::size_t i = 0; i < pts.size(); ++i) d[i] = (pts[i] - *hint.anchor_base).norm();
  } else if (hint.stem) {
    for (std::size_t i = 0; i < pts.size(); ++i) d[i] = hint.stem->distance(pts[i]);
  } else {
    Eigen::Vector3d dir = principalDirection(pts);
    if (dir.z() < 0) dir = -dir;
    for (std::size_t i = 0; i < pts.size(); ++i) d[i] = pts[i].dot(dir);
  }
  return d;
}

/// Tangent at the start (pointing into the leaf) or the end (pointing out of it) of a
/// polyline, over about `span` of arc length.
Eigen::Vector3d endTangent(const std::vector<Eigen::Vector3d>& line, bool at_end, double span) {
  const std::size_t n = line.size();
  const Eigen::Vector3d& e = at_end ? line[n - 1] : line[0];
  Eigen::Vector3d other = at_end ? line[0] : line[n - 1];
  double run = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const Eigen::Vector3d& a = at_end ? line[n - k] : line[k - 1];
    const Eigen::Vector3d& b = at_end ? line[n - 1 - k] : line[k];
    run += (b - a).norm();
    other = b;
    if (run >= span) break;
  }
  const Eigen::Vector3d t = at_end ? (e - other) : (other - e);
  return t.norm() > 0 ? t.normalized() : Eigen::Vector3d::UnitX();
}

/// How far along the base ray from `start` (direction `dir`) the stem surface is reached;
/// the closest approach to the axis when the ray never reaches the surface.
double extensionToStem(const StemAxis& stem, const Eigen::Vector3d& start, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d a = stem.direction;
  const Eigen::Vector3d w = (start - stem.point_base) - (start - stem.point_base).dot(a) * a;
  const Eigen::Vector3d b = dir - dir.dot(a) * a;
  const double bb = b.squaredNorm();
  if (bb < 1e-12) return 0;
  const double r = stem.radius_m;
  if (w.norm() <= r) return 0;
  const double wb = w.dot(b);
  const double disc = wb * wb - bb * (w.squaredNorm() - r * r);
  if (disc >= 0) {
    const double lambda = (-wb - std::sqrt(disc)) / bb;
    if (lambda >= 0) return lambda;
  }
  return std::max(0.0, -wb / bb);
}

/// Follows the leaf beyond its last trusted point along mixed-pixel rays (see RaySamples).
/// A ray alone says nothing about depth, so a point counts as seen only where rays of at
/// least two views pass it (multi-view consensus). Each step tries points in a cone ahead
/// of the tip and moves to the farthest one seen, so the extension bends with a drooping tip.
/// Appends the points it reaches to `poly`.
void trackTipAlongRays(const RaySamples& rays, std::vector<Eigen::Vector3d>& poly, const LeafSkeletonParams& params) {
  struct Ray {
    Eigen::Vector3d o, u;
    int view;
  };
  const Eigen::Vector3d start = poly.back();
  std::vector<Ray> near;
  int views = 0;
  for (std::size_t j = 0; j < rays.points_base.size(); ++j) {
    const Eigen::Vector3d o = rays.origins_base[j].cast<double>();
    const Eigen::Vector3d q = rays.points_base[j].cast<double>();
    const double range = (q - o).norm();
    if (range <= 0) continue;
    const Eigen::Vector3d u = (q - o) / range;
    const double l = (start - o).dot(u);
    // A mixed pixel reads farther than the surface it grazed, never nearer.
    if (l > range + params.tip_ray_tolerance_m) continue;
    if ((o + l * u - start).norm() <= params.max_tip_extension_m) {
      near.push_back({o, u, rays.view_index[j]});
      views = std::max(views, rays.view_index[j] + 1);
    }
  }
  if (views < 2) return;
  const double tol2 = params.tip_ray_tolerance_m * params.tip_ray_tolerance_m;
  // Number of views with a ray within the tolerance of p, and the summed squared distances.
  std::vector<double> best_d2(static_cast<std::size_t>(views));
  const auto support = [&](const Eigen::Vector3d& p, double& residual) {
    std::fill(best_d2.begin(), best_d2.end(), tol2 * 1.0001);
    for (const Ray& r : near) {
      const Eigen::Vector3d w = p - r.o;
      const double l = w.dot(r.u);
      if (l <= 0) continue;
      const double d2 = (w - l * r.u).squaredNorm();
      if (d2 < best_d2[static_cast<std::size_t>(r.view)]) best_d2[static_cast<std::size_t>(r.view)] = d2;
    }
    int seen = 0;
    residual = 0;
    for (double d2 : best_d2) {
      if (d2 <= tol2) {
        ++seen;
        residual += d2;
      }
    }
    return seen;
  };
  Eigen::Vector3d tip = start;
  Eigen::Vector3d dir = endTangent(poly, true, 0.015);
  const Eigen::Vector3d side0 = dir.unitOrthogonal();
  double travelled = 0;
  constexpr int kDistances = 3;
  constexpr double kMaxTurnRad = 0.5;
  while (travelled < params.max_tip_extension_m) {
    const Eigen::Vector3d side1 = dir.cross(side0.cross(dir).normalized()).normalized();
    const Eigen::Vector3d side2 = dir.cross(side1);
    double best_step = 0, best_res = 0;
    Eigen::Vector3d best_p = tip;
    for (int k = kDistances; k >= 1 && best_step == 0; --k) {
      const double step = params.tip_ray_max_gap_m * k / kDistances;
      for (int a = -2; a <= 2; ++a) {
        for (int b = -2; b <= 2; ++b) {
          const double ta = kMaxTurnRad * a / 2, tb = kMaxTurnRad * b / 2;
          const Eigen::Vector3d d = (dir + std::tan(ta) * side1 + std::tan(tb) * side2).normalized();
          const Eigen::Vector3d p = tip + step * d;
          double res = 0;
          if (support(p, res) < 2) continue;
          // Prefer going straight: penalise the turn like a tolerance-sized residual.
          res += tol2 * (a * a + b * b) / 8.0;
          if (best_step == 0 || res < best_res) {
            best_step = step;
            best_res = res;
            best_p = p;
          }
        }
      }
    }
    if (best_step == 0) break;
    dir = (best_p - tip).normalized();
    tip = best_p;
    travelled += best_step;
    poly.push_back(tip);
  }
}

/// Seeds (distance 0) at the points within root_band_m of the smallest entry of `d`.
std::vector<double> seedsNear(const std::vector<double>& d, double band) {
  const double dmin = *std::min_element(d.begin(), d.end());
  std::vector<double> seed(d.size(), kInf);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] <= dmin + band) seed[i] = 0;
  }
  return seed;
}

/// Extent of the points of slice `bin` beyond `node` along `dir`.
double reachBeyond(const std::vector<Eigen::Vector3d>& ptsd, const std::vector<double>& g, double slice, int bin,
                   const Eigen::Vector3d& node, const Eigen::Vector3d& dir) {
  double reach = 0;
  for (std::size_t i = 0; i < ptsd.size(); ++i) {
    if (g[i] < kInf && static_cast<int>(g[i] / slice) == bin) reach = std::max(reach, (ptsd[i] - node).dot(dir));
  }
  return reach;
}

Result<std::vector<Eigen::Vector3d>> geodesicMidrib(const std::vector<Eigen::Vector3f>& pts,
                                                    const std::vector<Eigen::Vector3d>& ptsd,
                                                    const LeafBaseHint& hint, const LeafSkeletonParams& params,
                                                    std::size_t& used) {
  const std::vector<double> rd = rootDistances(ptsd, hint);
  const RadiusGraph graph(pts, params.neighbour_radius_m);
  std::vector<double> g = graph.distances(seedsNear(rd, params.root_band_m), params.max_gap_m);
  // Against a stem, slice from the tip: the tip (farthest from the stem) is unambiguous, while
  // the part nearest the stem can be anywhere along a blade that touches it; fitLeafSkeleton
  // then cuts the skeleton where it first reaches the stem.
  const bool from_tip = hint.stem && !hint.root_base && !hint.anchor_base;
  if (from_tip) {
    std::size_t tip = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (g[i] < kInf && (g[tip] == kInf || g[i] > g[tip])) tip = i;
    }
    std::vector<double> dt(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) dt[i] = (ptsd[i] - ptsd[tip]).norm();
    g = graph.distances(seedsNear(dt, params.root_band_m), params.max_gap_m);
  }

  // One node per geodesic slice: the centroid of the slice's points.
  double gmax = 0;
  used = 0;
  for (double v : g) {
    if (v < kInf) {
      gmax = std::max(gmax, v);
      ++used;
    }
  }
  const int bins = static_cast<int>(gmax / params.slice_m) + 1;
  std::vector<Eigen::Vector3d> sum(static_cast<std::size_t>(bins), Eigen::Vector3d::Zero());
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (g[i] == kInf) continue;
    const auto b = static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(g[i] / params.slice_m)));
    sum[b] += ptsd[i];
    ++count[b];
  }
  std::vector<Eigen::Vector3d> nodes;
  std::vector<int> node_bin;
  for (int b = 0; b < bins; ++b) {
    if (count[static_cast<std::size_t>(b)] == 0) continue;
    nodes.push_back(sum[static_cast<std::size_t>(b)] / count[static_cast<std::size_t>(b)]);
    node_bin.push_back(b);
  }
  for (int pass = 0; pass < params.smoothing_passes && nodes.size() > 2; ++pass) {
    std::vector<Eigen::Vector3d> sm = nodes;
    for (std::size_t k = 1; k + 1 < nodes.size(); ++k) sm[k] = 0.25 * nodes[k - 1] + 0.5 * nodes[k] + 0.25 * nodes[k + 1];
    nodes.swap(sm);
  }
  if (nodes.size() < 2) {
    // A leaf shorter than two slices: its extent along the principal direction.
    std::vector<Eigen::Vector3d> reached;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (g[i] < kInf) reached.push_back(ptsd[i]);
    }
    Eigen::Vector3d dir = principalDirection(reached);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : reached) mean += p;
    mean /= static_cast<double>(reached.size());
    const Eigen::Vector3d root = ptsd[static_cast<std::size_t>(std::min_element(rd.begin(), rd.end()) - rd.begin())];
    if ((root - mean).dot(dir) > 0) dir = -dir;
    double lo = 0, hi = 0;
    for (const auto& p : reached) {
      lo = std::min(lo, (p - mean).dot(dir));
      hi = std::max(hi, (p - mean).dot(dir));
    }
    if (hi - lo <= 0) return makeError(ErrorCode::InvalidInput, "leaf points have no extent");
    return std::vector<Eigen::Vector3d>{mean + lo * dir, mean + hi * dir};
  }
  // The tip slice's centroid lies inside it: reach out to its farthest point.
  if (from_tip) {
    const Eigen::Vector3d t = endTangent(nodes, false, 3 * params.slice_m);
    const double reach = reachBeyond(ptsd, g, params.slice_m, node_bin.front(), nodes.front(), -t);
    if (reach > 0) nodes.insert(nodes.begin(), nodes.front() - reach * t);
    std::reverse(nodes.begin(), nodes.end());
  } else {
    const Eigen::Vector3d t = endTangent(nodes, true, 3 * params.slice_m);
    const double reach = reachBeyond(ptsd, g, params.slice_m, node_bin.back(), nodes.back(), t);
    if (reach > 0) nodes.push_back(nodes.back() + reach * t);
  }
  return nodes;
}

Result<std::vector<Eigen::Vector3d>> thesisMidrib(const std::vector<Eigen::Vector3d>& pts,
                                                  const LeafBaseHint& hint, const LeafSkeletonParams& params) {
  const int order = params.thesis_polynomial_order;
  if (order < 2 || order > 4) {
    return makeError(ErrorCode::InvalidInput, "thesis skeleton polynomial order " + std::to_string(order) +
                                                  " is outside 2..4; set thesis_polynomial_order to 2, 3 or 4");
  }
  // Plan frame: y' along the principal horizontal direction, x' across it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p.head<2>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d ay = es.eigenvectors().col(1);
  const Eigen::Vector2d ax(ay.y(), -ay.x());
  // x' = k y' + b by least squares.
  double syy = 0, sy = 0, sxy = 0, sx = 0;
  const double n = static_cast<double>(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector2d q = p.head<2>() - mean;
    const double x = q.dot(ax), y = q.dot(ay);
    syy += y * y;
    sy += y;
    sxy += x * y;
    sx += x;
  }
  const double det = n * syy - sy * sy;
  if (det <= 1e-12) return makeError(ErrorCode::InvalidInput, "leaf has no horizontal extent for the thesis fit");
  const double k = (n * sxy - sx * sy) / det;
  const double b = (sx - k * sy) / n;
  const Eigen::Vector2d origin = mean + b * ax;
  const Eigen::Vector2d dir = (k * ax + ay).normalized();
  std::vector<double> d(pts.size());
  double dmin = kInf, dmax = -kInf;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    d[i] = (pts[i].head<2>() - origin).dot(dir);
    dmin = std::min(dmin, d[i]);
    dmax = std::max(dmax, d[i]);
  }
  if (dmax - dmin < 0.005) {
    return makeError(ErrorCode::InvalidInput, "leaf spans under 5 mm in plan; the thesis fit needs a horizontal leaf");
  }
  // z = polynomial of d, on d scaled to [-1, 1] for conditioning.
  const double mid = 0.5 * (dmin + dmax), half = 0.5 * (dmax - dmin);
  Eigen::MatrixXd A(pts.size(), order + 1);
  Eigen::VectorXd z(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double u = (d[i] - mid) / half;
    double pw = 1;
    for (int c = 0; c <= order; ++c, pw *= u) A(static_cast<Eigen::Index>(i), c) = pw;
    z(static_cast<Eigen::Index>(i)) = pts[i].z();
  }
  const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(z);
  const auto curve = [&](double dd) {
    const double u = (dd - mid) / half;
    double zz = 0, pw = 1;
    for (int c = 0; c <= order; ++c, pw *= u) zz += coef(c) * pw;
    const Eigen::Vector2d xy = origin + dd * dir;
    return Eigen::Vector3d(xy.x(), xy.y(), zz);
  };
  // The base is the end nearer the stem (or anchor).
  const Eigen::Vector3d lo = curve(dmin), hi = curve(dmax);
  double dlo = 0, dhi = 0;
  if (hint.anchor_base) {
    dlo = (lo - *hint.anchor_base).norm();
    dhi = (hi - *hint.anchor_base).norm();
  } else if (hint.stem) {
    dlo = hint.stem->distance(lo);
    dhi = hint.stem->distance(hi);
  } else {
    dlo = lo.z();
    dhi = hi.z();
  }
  const bool forward = dlo <= dhi;
  const int steps = std::max(2, static_cast<int>(std::ceil((dmax - dmin) / 0.002)));
  std::vector<Eigen::Vector3d> line;
  for (int s = 0; s <= steps; ++s) {
    const double f = static_cast<double>(s) / steps;
    line.push_back(curve(forward ? dmin + f * (dmax - dmin) : dmax - f * (dmax - dmin)));
  }
  return line;
}

}  // namespace

double polylineLength(const std::vector<Eigen::Vector3d>& polyline) {
  double len = 0;
  for (std::size_t i = 1; i < polyline.size(); ++i) len += (polyline[i] - polyline[i - 1]).norm();
  return len;
}

Eigen::Vector3d pointAtArc(const std::vector<Eigen::Vector3d>& polyline, double arc_m) {
  if (polyline.empty()) return Eigen::Vector3d::Zero();
  double to_go = std::max(0.0, arc_m);
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const double seg = (polyline[i] - polyline[i - 1]).norm();
    if (seg >= to_go && seg > 0) return polyline[i - 1] + (to_go / seg) * (polyline[i] - polyline[i - 1]);
    to_go -= seg;
  }
  return polyline.back();
}

SkeletonProjection projectOntoSkeleton(const std::vector<Eigen::Vector3d>& polyline, const Eigen::Vector3d& p) {
  SkeletonProjection best;
  double best_d2 = kInf, arc = 0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const Eigen::Vector3d a = polyline[i - 1];
    const Eigen::Vector3d d = polyline[i] - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d off = p - (a + t * d);
    if (off.squaredNorm() < best_d2) {
      best_d2 = off.squaredNorm();
      best.arc_m = arc + t * std::sqrt(len2);
      best.offset = off;
      best.segment = i - 1;
    }
    arc += std::sqrt(len2);
  }
  return best;
}

Result<LeafMidrib> traceLeafMidrib(const std::vector<Eigen::Vector3f>& points_base, const LeafBaseHint& hint,
                                   const LeafSkeletonParams& params) {
  std::vector<Eigen::Vector3f> pts;
  std::vector<Eigen::Vector3d> ptsd;
  for (const auto& p : points_base) {
    if (!p.allFinite()) continue;
    pts.push_back(p);
    ptsd.push_back(p.cast<double>());
  }
  if (pts.size() < 3) {
    return makeError(ErrorCode::InvalidInput, "a leaf skeleton needs at least 3 points, got " +
                                                  std::to_string(pts.size()));
  }
  LeafMidrib midrib;
  auto line = params.method == SkeletonMethod::Thesis ? thesisMidrib(ptsd, hint, params)
                                                      : geodesicMidrib(pts, ptsd, hint, params, midrib.points_used);
  if (!line) return line.error();
  if (params.method == SkeletonMethod::Thesis) midrib.points_used = pts.size();
  midrib.polyline_base = std::move(*line);
  return midrib;
}

LeafSkeleton completeLeafSkeleton(const LeafMidrib& midrib, const LeafBaseHint& hint, const LeafSkeletonParams& params,
                                  const RaySamples* rays) {
  LeafSkeleton skel;
  skel.points_used = midrib.points_used;
  std::vector<Eigen::Vector3d> poly = midrib.polyline_base;

  // Base: to the anchor, or back along the first direction to the stem surface.
  if (hint.anchor_base) {
    const double gap = (poly.front() - *hint.anchor_base).norm();
    if (gap > 1e-6 && gap <= params.max_base_extension_m) {
      poly.insert(poly.begin(), *hint.anchor_base);
      skel.base_extension_m = gap;
    }
  } else if (hint.stem) {
    // A skeleton rooted below the collar runs along the stem before it leaves it: the leaf
    // starts where it last touches the stem, seen from the tip. Where the stem is hidden the
    // skeleton may never come that close: then it touches where it first comes within the
    // margin of its closest approach.
    double closest = kInf;
    for (const auto& q : poly) closest = std::min(closest, hint.stem->distance(q));
    const double touch = std::max(hint.stem->radius_m, closest) + params.stem_touch_margin_m;
    for (std::size_t k = poly.size() - 1; k-- > 1;) {
      if (hint.stem->distance(poly[k]) <= touch) {
        poly.erase(poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(k));
        break;
      }
    }
    if (poly.size() >= 2 && params.max_base_extension_m > 0) {
      // The traced midrib's first centimetres bend down into the stem where leaf and stem
      // points meet, so its first direction alone puts the collar low: blend in the
      // horizontal direction towards the axis.
      const Eigen::Vector3d& a = hint.stem->direction;
      Eigen::Vector3d inward = hint.stem->point_base - poly.front();
      inward -= inward.dot(a) * a;
      Eigen::Vector3d back = -endTangent(poly, false, 0.015);
      if (inward.norm() > 1e-9) {
        const double f = params.base_inward_weight;
        back = ((1 - f) * back + f * inward.normalized()).normalized();
      }
      const double lambda = std::min(params.max_base_extension_m, extensionToStem(*hint.stem, poly.front(), back));
      if (lambda > 1e-6) {
        poly.insert(poly.begin(), poly.front() + lambda * back);
        skel.base_extension_m = lambda;
      }
    }
  }

  // Tip: as far as mixed-pixel rays support it, then the unseen allowance.
  const double before_tip = polylineLength(poly);
  if (rays && params.max_tip_extension_m > 0 && rays->points_base.size() == rays->origins_base.size() &&
      rays->view_index.size() == rays->points_base.size()) {
    trackTipAlongRays(*rays, poly, params);
  }
  if (params.tip_allowance_m > 0) poly.push_back(poly.back() + params.tip_allowance_m * endTangent(poly, true, 0.01));
  skel.length_m = polylineLength(poly);
  skel.tip_extension_m = skel.length_m - before_tip;
  skel.polyline_base = std::move(poly);
  return skel;
}

Result<LeafSkeleton> fitLeafSkeleton(const std::vector<Eigen::Vector3f>& points_base, const LeafBaseHint& hint,
                                     const LeafSkeletonParams& params, const RaySamples* rays) {
  auto midrib = traceLeafMidrib(points_base, hint, params);
  if (!midrib) return midrib.error();
  return completeLeafSkeleton(*midrib, hint, params, rays);
}

}  // namespace phenoarm::core
