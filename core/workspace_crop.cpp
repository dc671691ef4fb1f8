// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/workspace_crop.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Dense>

#include "core/cloud_selection.h"

namespace phenoarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
/// Angular sectors of the pot-radius estimate: a leaf hanging over the rim spoils a few.
constexpr int kPotSectors = 24;
constexpr std::size_t kMinSectorPoints = 4;
/// Soil points that the pot-radius search looks below and above the soil.
constexpr double kPotBandBelowM = 0.03;
/// Stem points are searched this high above the rim.
constexpr double kStemSearchLowM = 0.01;
constexpr double kStemSearchHighM = 0.05;
constexpr std::size_t kMinStemPoints = 5;
/// Wall hypotheses are scored on at most this many points.
constexpr std::size_t kWallSample = 1500;
/// A leaf is at most ~0.1 m wide; a wall in the box spans much of the box.
constexpr double kMinWallWidthM = 0.20;
/// Half width of the ring around the pot radius where the rim's height is looked for.
constexpr double kRimWidthM = 0.01;
/// A maize seedling's stem is at most ~2 cm thick.
constexpr double kStemNearM = 0.02;

/// The q-quantile (0..1) of `values`, reordering them; NaN for none.
double quantile(std::vector<double>& values, double q) {
  if (values.empty()) return kNaN;
  const auto k = static_cast<std::ptrdiff_t>(std::clamp(q, 0.0, 1.0) * (values.size() - 1) + 0.5);
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

/// A non-vertical plane z = a x + b y + c.
struct HeightPlane {
  double a = 0, b = 0, c = 0;
  double at(double x, double y) const { return a * x + b * y + c; }
  double at(const Eigen::Vector3f& p) const { return at(p.x(), p.y()); }
};

/// Least-squares z = a x + b y + c through `points`, about their centroid for conditioning.
HeightPlane fitHeightPlane(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d row(p.x() - mean.x(), p.y() - mean.y(), 1.0);
    A += row * row.transpose();
    rhs += row * (p.z() - mean.z());
  }
  const Eigen::Vector3d s = A.ldlt().solve(rhs);
  HeightPlane plane;
  plane.a = std::isfinite(s[0]) ? s[0] : 0.0;
  plane.b = std::isfinite(s[1]) ? s[1] : 0.0;
  plane.c = mean.z() - plane.a * mean.x() - plane.b * mean.y() + (std::isfinite(s[2]) ? s[2] : 0.0);
  return plane;
}

/// Kasa's algebraic circle fit; false when degenerate.
bool fitCircle(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d& centre,
               double& radius) {
  if (points.size() < 3) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d q = p - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    A += row * row.transpose();
    rhs -= row * q.squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector2d c(-0.5 * s[0], -0.5 * s[1]);
  const double r2 = c.squaredNorm() - s[2];
  if (!s.allFinite() || !(r2 > 0)) return false;
  centre = mean + c;
  radius = std::sqrt(r2);
  return true;
}

Eigen::Vector2d xyOf(const Eigen::Vector3f& p) {
  return {p.x(), p.y()};
}

/// Median x and y of the points at `indices` (each coordinate separately).
Eigen::Vector2d medianXy(const std::vector<Eigen::Vector3f>& pts,
                         const std::vector<std::size_t>& indices) {
  std::vector<double> xs, ys;
  for (std::size_t i : indices) {
    xs.push_back(pts[i].x());
    ys.push_back(pts[i].y());
  }
  return {quantile(xs, 0.5), quantile(ys, 0.5)};
}

/// The points of `indices` confident enough to fit models to; all of them when fewer than
/// a third pass (a sensor without confidence, or one that reads low everywhere).
std::vector<std::size_t> confidentPoints(const MergedCloud& cloud,
                                         const std::vector<std::size_t>& indices,
                                         float min_confidence) {
  if (cloud.confidence.size() != cloud.points_base.size() || min_confidence <= 0) return indices;
  std::vector<std::size_t> confident;
  confident.reserve(indices.size());
  for (std::size_t i : indices) {
    if (cloud.confidence[i] >= min_confidence) confident.push_back(i);
  }
  return 3 * confident.size() >= indices.size() ? confident : indices;
}

/// The soil: densest height bin low in the box, refined by an iteratively trimmed plane fit.
struct SoilFit {
  bool found = false;
  HeightPlane plane;
  double noise_m = 0;
  std::vector<std::size_t> inliers;
};

SoilFit findSoil(const std::vector<Eigen::Vector3f>& pts,
                 const std::vector<std::size_t>& candidates, double z_low,
                 const CropParams& params) {
  SoilFit fit;
  const double bin = std::max(params.soil_bin_m, 1e-4);
  const int bins = std::max(1, static_cast<int>(std::ceil(params.soil_search_height_m / bin)));
  std::vector<std::size_t> histogram(static_cast<std::size_t>(bins), 0);
  for (std::size_t i : candidates) {
    const int b = static_cast<int>((pts[i].z() - z_low) / bin);
    if (b >= 0 && b < bins) ++histogram[static_cast<std::size_t>(b)];
  }
  // Three-bin sums, so a surface straddling a bin edge is not split in two.
  int best = -1;
  std::size_t best_count = 0;
  for (int b = 0; b < bins; ++b) {
    std::size_t sum = histogram[static_cast<std::size_t>(b)];
    if (b > 0) sum += histogram[static_cast<std::size_t>(b - 1)];
    if (b + 1 < bins) sum += histogram[static_cast<std::size_t>(b + 1)];
    if (sum > best_count) {
      best_count = sum;
      best = b;
    }
  }
  if (best < 0 || histogram[static_cast<std::size_t>(best)] < params.soil_min_points) return fit;

  const double z0 = z_low + (best + 0.5) * bin;
  std::vector<std::size_t> slab;
  for (std::size_t i : candidates) {
    if (std::abs(pts[i].z() - z0) < params.soil_fit_band_m) slab.push_back(i);
  }
  // Only the slab's part near its own centre: a table edge or a leaf at the same height
  // farther out is not soil.
  const Eigen::Vector2d centre = medianXy(pts, slab);
  std::vector<std::size_t> near;
  for (std::size_t i : slab) {
    if ((xyOf(pts[i]) - centre).norm() < params.max_pot_radius_m) near.push_back(i);
  }
  HeightPlane plane;
  plane.c = z0;
  double sigma = params.soil_fit_band_m / 3.0;
  std::vector<std::size_t> inliers = near;
  for (int iteration = 0; iteration < 4; ++iteration) {
    if (inliers.size() < params.soil_min_points) return fit;
    std::vector<Eigen::Vector3d> xyz;
    xyz.reserve(inliers.size());
    for (std::size_t i : inliers) xyz.push_back(pts[i].cast<double>());
    plane = fitHeightPlane(xyz);
    std::vector<double> abs_res;
    for (std::size_t i : inliers) abs_res.push_back(std::abs(pts[i].z() - plane.at(pts[i])));
    // MAD to sigma for a normal distribution; floor 1 mm so a perfect fixture still works.
    sigma = std::max(0.001, 1.4826 * quantile(abs_res, 0.5));
    std::vector<std::size_t> next;
    for (std::size_t i : near) {
      if (std::abs(pts[i].z() - plane.at(pts[i])) < 2.5 * sigma) next.push_back(i);
    }
    inliers.swap(next);
  }
  if (inliers.size() < params.soil_min_points) return fit;
  fit.found = true;
  fit.plane = plane;
  fit.noise_m = sigma;
  fit.inliers = std::move(inliers);
  return fit;
}

/// Refits the soil plane to the points within `max_r` of the pot axis (but not within
/// `min_r`, the stem): the pot's inner wall and the mixed pixels along the rim would pull
/// the first fit up.
void refitSoil(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& candidates,
               const Eigen::Vector2d& axis, double min_r, double max_r, SoilFit& soil) {
  for (int iteration = 0; iteration < 2; ++iteration) {
    std::vector<std::size_t> inliers;
    std::vector<Eigen::Vector3d> xyz;
    for (std::size_t i : candidates) {
      const double r = (xyOf(pts[i]) - axis).norm();
      if (r < min_r || r > max_r ||
          std::abs(pts[i].z() - soil.plane.at(pts[i])) > 2.5 * soil.noise_m)
        continue;
      inliers.push_back(i);
      xyz.push_back(pts[i].cast<double>());
    }
    if (inliers.size() < 10) return;
    soil.plane = fitHeightPlane(xyz);
    std::vector<double> abs_res;
    for (std::size_t i : inliers) abs_res.push_back(std::abs(pts[i].z() - soil.plane.at(pts[i])));
    soil.noise_m = std::max(0.001, 1.4826 * quantile(abs_res, 0.5));
    soil.inliers = std::move(inliers);
  }
}

/// The pot: axis and rim radius from the ring of points around the soil.
struct PotFit {
  bool found = false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;
};

PotFit findPot(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& candidates,
               const SoilFit& soil, const CropParams& params) {
  PotFit pot;
  Eigen::Vector2d centre = medianXy(pts, soil.inliers);
  auto inBand = [&](const Eigen::Vector3f& p) {
    const double dz = p.z() - soil.plane.at(p);
    return dz > -kPotBandBelowM && dz < params.rim_search_height_m;
  };
  std::vector<std::size_t> band;
  for (std::size_t i : candidates) {
    if (inBand(pts[i]) && (xyOf(pts[i]) - centre).norm() < params.max_pot_radius_m)
      band.push_back(i);
  }
  // The rim's outer edge is seen from above all round, while the pot's outer wall shows on
  // the cameras' side only and its inner wall on the far side: so each angular sector's
  // outer edge (95th percentile of the radius) is a point of the lip circle, and a circle
  // fit to the sectors' edges gives the axis without that bias. Sectors where a leaf hangs
  // over the rim are outliers, dropped by their residual; three rounds move the centre
  // from the first guess (the visible soil's median, biased away from the cameras).
  double radius = 0;
  for (int iteration = 0; iteration < 3; ++iteration) {
    std::vector<std::vector<double>> sectors(kPotSectors);
    for (std::size_t i : band) {
      const Eigen::Vector2d d = xyOf(pts[i]) - centre;
      const int s = static_cast<int>((std::atan2(d.y(), d.x()) + kPi) / (2 * kPi) * kPotSectors) %
                    kPotSectors;
      sectors[static_cast<std::size_t>(s)].push_back(d.norm());
    }
    std::vector<Eigen::Vector2d> edges;
    std::vector<double> edge_radii;
    for (int s = 0; s < kPotSectors; ++s) {
      auto& r = sectors[static_cast<std::size_t>(s)];
      if (r.size() < kMinSectorPoints) continue;
      const double a = (s + 0.5) / kPotSectors * 2 * kPi - kPi;
      const double edge = quantile(r, 0.95);
      edges.push_back(centre + edge * Eigen::Vector2d(std::cos(a), std::sin(a)));
      edge_radii.push_back(edge);
    }
    if (edges.size() < kPotSectors / 3) return pot;
    const double median_edge = quantile(edge_radii, 0.5);
    std::vector<double> deviation;
    for (const auto& e : edges) deviation.push_back(std::abs((e - centre).norm() - median_edge));
    const double spread = std::max(0.003, 3.0 * quantile(deviation, 0.5));
    std::vector<Eigen::Vector2d> inliers;
    for (const auto& e : edges) {
      if (std::abs((e - centre).norm() - median_edge) < spread) inliers.push_back(e);
    }
    Eigen::Vector2d c;
    double r = 0;
    if (inliers.size() < kPotSectors / 3 || !fitCircle(inliers, c, r) ||
        r > params.max_pot_radius_m || (c - centre).norm() > median_edge) {
      return pot;
    }
    centre = c;
    radius = r;
  }
  pot.radius = radius;

  pot.centre = centre;
  pot.found = true;
  return pot;
}

/// The rim's height: the densest height bin of the ring around the pot radius clear of the
/// soil's noise (3 sigma), whose points would otherwise outnumber the rim's, refined to the
/// median of the points near that bin; the soil height when nothing is there (soil level
/// with the rim).
double findRim(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& candidates,
               const SoilFit& soil, const PotFit& pot, const CropParams& params) {
  const double soil_z = soil.plane.at(pot.centre.x(), pot.centre.y());
  const double clear_z = 3.0 * soil.noise_m;
  const double bin = std::max(params.soil_bin_m, 1e-4);
  const int bins = std::max(1, static_cast<int>(std::ceil(params.rim_search_height_m / bin)));
  std::vector<std::size_t> histogram(static_cast<std::size_t>(bins), 0);
  std::vector<double> heights;
  for (std::size_t i : candidates) {
    const double r = (xyOf(pts[i]) - pot.centre).norm();
    const double dz = pts[i].z() - soil_z;
    if (r < pot.radius - kRimWidthM || r > pot.radius + kRimWidthM || dz < clear_z) continue;
    const int b = static_cast<int>(dz / bin);
    if (b >= 0 && b < bins) {
      ++histogram[static_cast<std::size_t>(b)];
      heights.push_back(dz);
    }
  }
  const auto peak = std::max_element(histogram.begin(), histogram.end());
  if (*peak == 0) return soil_z;
  const double centre = (static_cast<double>(peak - histogram.begin()) + 0.5) * bin;
  std::vector<double> near;
  for (double dz : heights) {
    if (std::abs(dz - centre) < bin) near.push_back(dz);
  }
  return soil_z + quantile(near, 0.5);
}

/// The stem axis just above the rim: the median position of the points there, then again
/// of those near it, so leaves that reach the same height barely pull it. `axis` if too few.
Eigen::Vector2d findStemXy(const std::vector<Eigen::Vector3f>& pts,
                           const std::vector<std::size_t>& candidates, const Eigen::Vector2d& axis,
                           double cylinder, double base_z) {
  std::vector<std::size_t> stem;
  for (std::size_t i : candidates) {
    const double dz = pts[i].z() - base_z;
    if (dz > kStemSearchLowM && dz < kStemSearchHighM && (xyOf(pts[i]) - axis).norm() < cylinder)
      stem.push_back(i);
  }
  if (stem.size() < kMinStemPoints) return axis;
  Eigen::Vector2d xy = medianXy(pts, stem);
  std::vector<std::size_t> near;
  for (std::size_t i : stem) {
    if ((xyOf(pts[i]) - xy).norm() < kStemNearM) near.push_back(i);
  }
  return near.size() >= kMinStemPoints ? medianXy(pts, near) : xy;
}

/// A wall: a vertical plane n.p + d = 0 (unit horizontal n towards the pot) and the
/// distance from it within which points are the wall's.
struct WallFit {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();
  double margin_m = 0;
};

/// Deterministic RANSAC of the largest vertical plane at least wall_min_distance_m from
/// `axis` (a line in the horizontal projection), scored on at most kWallSample points for
/// speed, refined by a least-squares line through its inliers, then checked for count,
/// height and width.
bool findWall(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& candidates,
              const Eigen::Vector2d& axis, const CropParams& params, WallFit& wall) {
  if (candidates.size() < std::max<std::size_t>(params.wall_min_points, 2)) return false;
  const std::size_t stride = (candidates.size() + kWallSample - 1) / kWallSample;
  std::vector<Eigen::Vector2d> sample;
  for (std::size_t k = 0; k < candidates.size(); k += stride)
    sample.push_back(xyOf(pts[candidates[k]]));
  std::mt19937 rng(0x5eed);  // the engine's sequence is fixed by the standard
  std::size_t best_count = 0;
  Eigen::Vector2d n = Eigen::Vector2d::Zero();
  double d = 0;
  for (int it = 0; it < params.wall_ransac_iterations; ++it) {
    const Eigen::Vector2d a = sample[rng() % sample.size()];
    const Eigen::Vector2d b = sample[rng() % sample.size()];
    const Eigen::Vector2d along = b - a;
    if (along.norm() < 0.05) continue;
    Eigen::Vector2d hn = Eigen::Vector2d(-along.y(), along.x()).normalized();
    double hd = -hn.dot(a);
    if (hn.dot(axis) + hd < 0) {
      hn = -hn;
      hd = -hd;
    }
    if (hn.dot(axis) + hd < params.wall_min_distance_m) continue;
    std::size_t count = 0;
    for (const auto& q : sample) count += std::abs(hn.dot(q) + hd) < params.wall_inlier_m;
    if (count > best_count) {
      best_count = count;
      n = hn;
      d = hd;
    }
  }
  if (best_count == 0) return false;
  std::vector<std::size_t> inliers;
  for (int round = 0; round < 2; ++round) {
    inliers.clear();
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t i : candidates) {
      if (std::abs(n.dot(xyOf(pts[i])) + d) < params.wall_inlier_m) {
        inliers.push_back(i);
        mean += xyOf(pts[i]);
      }
    }
    if (inliers.size() < params.wall_min_points) return false;
    mean /= static_cast<double>(inliers.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (std::size_t i : inliers)
      scatter += (xyOf(pts[i]) - mean) * (xyOf(pts[i]) - mean).transpose();
    // The normal is the direction of least spread.
    Eigen::Vector2d refined =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(0);
    if (refined.dot(n) < 0) refined = -refined;
    n = refined;
    d = -n.dot(mean);
  }
  if (n.dot(axis) + d < params.wall_min_distance_m) return false;
  const Eigen::Vector2d t(-n.y(), n.x());
  std::vector<double> heights, widths, residuals;
  for (std::size_t i : inliers) {
    heights.push_back(pts[i].z());
    widths.push_back(t.dot(xyOf(pts[i])));
    residuals.push_back(std::abs(n.dot(xyOf(pts[i])) + d));
  }
  const double height = quantile(heights, 0.95) - quantile(heights, 0.05);
  const double width = quantile(widths, 0.95) - quantile(widths, 0.05);
  if (height < params.wall_min_height_m || width < kMinWallWidthM) return false;
  // 3.5 sigma of the wall's own noise, which at 1.4 m is twice that of the plant.
  wall.margin_m = std::max(params.wall_margin_m, 3.5 * 1.4826 * quantile(residuals, 0.5));
  wall.plane = Eigen::Vector4d(n.x(), n.y(), 0.0, d);
  return true;
}

std::string formatMm(double metres) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << metres * 1e3 << " mm";
  return s.str();
}

/// Finds the soil and the pot among `candidates` (fitted to the confident points `fit`),
/// fills the soil, pot and stem fields of `result` and marks in `remove` the pot and soil.
void removePotAndSoil(const std::vector<Eigen::Vector3f>& pts,
                      const std::vector<std::size_t>& candidates,
                      const std::vector<std::size_t>& fit, double z_low, const CropParams& params,
                      CropResult& result, std::vector<std::uint8_t>& remove) {
  SoilFit soil = findSoil(pts, fit, z_low, params);
  if (!soil.found) {
    result.warnings.push_back(
        "crop: no soil surface found in the lowest " + formatMm(params.soil_search_height_m) +
        " of the crop box; heights cannot be referred to the soil and the pot "
        "was not removed");
    return;
  }
  result.soil_found = true;
  const PotFit pot = findPot(pts, fit, soil, params);
  Eigen::Vector2d axis = medianXy(pts, soil.inliers);
  double cylinder = 0;
  double top_z = 0;   // inside the cylinder, lower points are pot or soil
  double base_z = 0;  // the stem is searched above this: the rim or the soil
  if (pot.found) {
    // 0.8: clear of the inner wall (pot wall 3 mm, rim lip 4 mm) by a few range sigmas.
    refitSoil(pts, fit, pot.centre, params.stem_keep_radius_m, 0.8 * pot.radius, soil);
    const double rim_z = findRim(pts, fit, soil, pot, params);
    result.pot_found = true;
    base_z = rim_z;
    result.pot_center_xy = pot.centre;
    result.pot_radius_m = pot.radius;
    result.pot_rim_height_m = rim_z;
    axis = pot.centre;
    cylinder = pot.radius + params.pot_radius_margin_m;
    top_z = rim_z + params.pot_top_margin_m;
  } else {
    // Without a rim, remove the soil disc only: its extent is that of the soil points.
    std::vector<double> radii;
    for (std::size_t i : soil.inliers) radii.push_back((xyOf(pts[i]) - axis).norm());
    cylinder = quantile(radii, 0.98) + params.pot_radius_margin_m;
    base_z = soil.plane.at(axis.x(), axis.y());
    top_z = base_z + params.soil_margin_m;
    result.warnings.push_back(
        "crop: no pot rim found around the soil; only the soil surface was removed");
  }
  result.soil_height_m = soil.plane.at(axis.x(), axis.y());
  result.soil_noise_m = soil.noise_m;
  result.soil_tilt_rad = std::atan(std::hypot(soil.plane.a, soil.plane.b));
  if (result.soil_tilt_rad > 5.0 * kPi / 180.0) {
    result.warnings.push_back(
        "crop: the soil surface is tilted by more than 5 degrees; heights are measured "
        "from its height at the pot axis");
  }

  result.stem_xy = findStemXy(pts, fit, axis, cylinder, base_z);
  for (std::size_t i : candidates) {
    const Eigen::Vector3f& p = pts[i];
    const Eigen::Vector2d xy = xyOf(p);
    if ((xy - axis).norm() >= cylinder) continue;
    const bool at_stem = (xy - result.stem_xy).norm() < params.stem_keep_radius_m;
    const double cut = at_stem ? soil.plane.at(p) + params.stem_soil_margin_m
                               : std::max(top_z, soil.plane.at(p) + params.soil_margin_m);
    if (p.z() < cut) {
      remove[i] = 1;
      ++result.pot_soil_points;
    }
  }
}

}  // namespace

CropResult cropToWorkspace(const MergedCloud& cloud, const Workspace& workspace,
                           const CropParams& params) {
  CropResult result;
  result.soil_height_m = kNaN;
  const std::vector<Eigen::Vector3f>& pts = cloud.points_base;
  result.input_points = pts.size();
  const Eigen::Vector3f lo = workspace.crop_min_base.cast<float>();
  const Eigen::Vector3f hi = workspace.crop_max_base.cast<float>();

  std::vector<std::size_t> in_box;
  in_box.reserve(pts.size() / 4);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f& p = pts[i];
    // Written so that NaN fails every test and lands outside.
    if (p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() &&
        p.z() >= lo.z() && p.z() <= hi.z()) {
      in_box.push_back(i);
    }
  }
  result.outside_box = pts.size() - in_box.size();
  result.in_box = selectPoints(cloud, in_box);
  if (in_box.empty()) {
    result.plant = result.in_box;
    result.warnings.push_back(pts.empty()
                                  ? "crop: the merged cloud is empty (no valid samples in any view)"
                                  : "crop: no point lies inside the workspace crop box; check "
                                    "workspace.crop_min_base/crop_max_base in session.json and "
                                    "that the plant is in view");
    return result;
  }

  const double table_top = workspace.table_height_m + params.table_margin_m;
  std::vector<std::size_t> candidates;
  candidates.reserve(in_box.size());
  for (std::size_t i : in_box) {
    if (pts[i].z() < table_top) {
      ++result.table_points;
    } else {
      candidates.push_back(i);
    }
  }

  const std::vector<std::size_t> fit =
      confidentPoints(cloud, candidates, params.fit_min_confidence);
  std::vector<std::uint8_t> remove(pts.size(), 0);
  removePotAndSoil(pts, candidates, fit, std::max<double>(lo.z(), table_top), params, result,
                   remove);

  std::vector<std::size_t> left;
  for (std::size_t i : candidates) {
    if (!remove[i]) left.push_back(i);
  }
  // Walls are looked for far enough from the plant: from the pot's axis, else the stem's,
  // else the middle of the box.
  const Eigen::Vector2d axis =
      result.pot_found    ? result.pot_center_xy
      : result.soil_found ? result.stem_xy
                          : Eigen::Vector2d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  for (int w = 0; w < params.max_walls; ++w) {
    WallFit wall;
    if (!findWall(pts, confidentPoints(cloud, left, params.fit_min_confidence), axis, params, wall))
      break;
    result.walls.push_back(wall.plane);
    std::vector<std::size_t> next;
    for (std::size_t i : left) {
      if (wall.plane.head<3>().dot(pts[i].cast<double>()) + wall.plane[3] < wall.margin_m) {
        ++result.wall_points;
      } else {
        next.push_back(i);
      }
    }
    left.swap(next);
  }

  result.plant = selectPoints(cloud, left);
  if (left.empty()) {
    result.warnings.push_back(
        "crop: nothing is left after removing table, pot, soil and wall; is there a plant "
        "in the crop box?");
  }
  return result;
}

}  // namespace phenoarm::core
