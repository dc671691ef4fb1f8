// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/seg4maize_plant.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/ply_io.h"
#include "core/types.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<Eigen::Vector3d>;

/// The number in "N.ply" or "plant_N", or -1.
long numberIn(const std::string& s, const std::string& prefix, const std::string& suffix) {
  if (s.size() <= prefix.size() + suffix.size() || s.compare(0, prefix.size(), prefix) != 0 ||
      s.compare(s.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return -1;
  }
  const std::string digits = s.substr(prefix.size(), s.size() - prefix.size() - suffix.size());
  if (digits.empty() ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stol(digits);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Principal axes of `pts` (columns, by decreasing variance) and their standard deviations.
std::pair<Eigen::Matrix3d, Eigen::Vector3d> principalAxes(const Points& pts,
                                                          Eigen::Vector3d& centroid) {
  centroid.setZero();
  for (const auto& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - centroid) * (p - centroid).transpose();
  cov /= static_cast<double>(pts.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Matrix3d axes;
  Eigen::Vector3d sd;
  for (int k = 0; k < 3; ++k) {
    axes.col(k) = es.eigenvectors().col(2 - k);
    sd[k] = std::sqrt(std::max(0.0, es.eigenvalues()[2 - k]));
  }
  return {axes, sd};
}

/// Median narrower width of the stem's cross-section over the slices of its lower half
/// (raw units): see Seg4MaizeParams::diameter_slices.
double stemDiameter(const Points& stem, const Eigen::Vector3d& up, double t0, double length,
                    int slices) {
  const Eigen::Vector3d a = up.unitOrthogonal(), b = up.cross(a);
  std::vector<double> widths;
  const double dt = length / std::max(1, slices);
  for (int s = 0; s < slices / 2; ++s) {
    std::vector<Eigen::Vector2d> q;
    for (const auto& p : stem) {
      const double t = p.dot(up) - t0;
      if (t >= s * dt && t < (s + 1) * dt) q.emplace_back(p.dot(a), p.dot(b));
    }
    if (q.size() < 8) continue;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& v : q) c += v;
    c /= static_cast<double>(q.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& v : q) cov += (v - c) * (v - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    double width = 1e300;
    for (int k = 0; k < 2; ++k) {
      double lo = 1e300, hi = -1e300;
      for (const auto& v : q) {
        const double x = (v - c).dot(es.eigenvectors().col(k));
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      width = std::min(width, hi - lo);
    }
    widths.push_back(width);
  }
  return median(widths);
}

}  // namespace

std::vector<fs::path> listSeg4MaizePlants(const fs::path& root) {
  std::vector<std::pair<long, fs::path>> found;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return {};
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const long n = numberIn(entry.path().filename().string(), "plant_", "");
    if (n >= 0 && entry.is_directory()) found.emplace_back(n, entry.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

Result<Seg4MaizePlant> loadSeg4MaizePlant(const fs::path& folder, const Seg4MaizeParams& params) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return makeError(ErrorCode::NotFound,
                     "seg4maize plant folder " + folder.string() + " does not exist");
  }
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const long n = numberIn(entry.path().filename().string(), "", ".ply");
    if (n >= 0) files.emplace_back(n, entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty() || files.front().first != 1) {
    return makeError(ErrorCode::NotFound,
                     "seg4maize plant folder " + folder.string() +
                         " has no 1.ply (the stem, by the dataset's convention)");
  }
  if (files.size() < 2) {
    return makeError(ErrorCode::InvalidInput,
                     "seg4maize plant folder " + folder.string() +
                         " holds only the stem (1.ply); a plant needs leaf files 2.ply, ...");
  }
  Seg4MaizePlant plant;
  plant.name = folder.filename().string();
  Points raw;
  std::vector<std::uint32_t> labels;
  Points stem;
  for (std::size_t k = 0; k < files.size(); ++k) {
    auto pts = readPlyVertices(files[k].second);
    if (!pts) return pts.error();
    const std::uint32_t label = k == 0 ? kLabelStem : leafLabel(static_cast<int>(k));
    if (k == 0) stem = *pts;
    raw.insert(raw.end(), pts->begin(), pts->end());
    labels.insert(labels.end(), pts->size(), label);
    plant.organ_files.push_back(files[k].second.filename().string());
  }
  plant.leaf_count = static_cast<int>(files.size()) - 1;
  if (stem.size() < 10) {
    return makeError(ErrorCode::InvalidInput, "the stem " + (folder / "1.ply").string() + " has " +
                                                  std::to_string(stem.size()) +
                                                  " points; at least 10 give its axis");
  }

  // The stem is the plant's most elongated organ: its principal axis is up. Leaves arch up
  // and out from the stem and rarely hang below its base, so the end with fewer plant
  // points beyond it is the base.
  Eigen::Vector3d centroid;
  const auto [axes, sd] = principalAxes(stem, centroid);
  if (!(sd[0] > 2 * sd[1])) {
    return makeError(ErrorCode::InvalidInput, "the stem " + (folder / "1.ply").string() +
                                                  " is not elongated (principal spreads " +
                                                  std::to_string(sd[0]) + " and " +
                                                  std::to_string(sd[1]) + "): no up axis from it");
  }
  Eigen::Vector3d up = axes.col(0);
  const auto stemRange = [&](const Eigen::Vector3d& u) {
    double lo = 1e300, hi = -1e300;
    for (const auto& p : stem) {
      lo = std::min(lo, p.dot(u));
      hi = std::max(hi, p.dot(u));
    }
    return std::make_pair(lo, hi);
  };
  auto [lo, hi] = stemRange(up);
  std::size_t below = 0, above = 0;
  for (const auto& p : raw) {
    below += p.dot(up) < lo;
    above += p.dot(up) > hi;
  }
  if (below > above) {
    up = -up;
    std::tie(lo, hi) = stemRange(up);
  }
  plant.up_raw = up;
  const double length_raw = hi - lo;

  const double diameter_raw = stemDiameter(stem, up, lo, length_raw, params.diameter_slices);
  double best = 1e300;
  for (const auto& [unit, scale] :
       {std::pair<const char*, double>{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}}) {
    const double miss = std::abs(std::log(diameter_raw * scale / params.typical_stem_diameter_m));
    if (diameter_raw > 0 && miss < best) {
      best = miss;
      plant.unit = unit;
      plant.metres_per_unit = scale;
    }
  }
  if (plant.unit.empty()) {
    return makeError(
        ErrorCode::InvalidInput,
        "the stem " + (folder / "1.ply").string() +
            " has no slice wide enough to measure its thickness; cannot tell the unit");
  }
  plant.stem_diameter_m = diameter_raw * plant.metres_per_unit;
  plant.stem_length_m = length_raw * plant.metres_per_unit;

  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  std::size_t n_base = 0;
  for (const auto& p : stem) {
    if (p.dot(up) <= lo + params.base_fraction * length_raw) {
      base += p;
      ++n_base;
    }
  }
  base /= static_cast<double>(n_base);
  base += (lo - base.dot(up)) * up;  // down to the lowest stem point along the axis

  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  plant.points.reserve(raw.size());
  for (const auto& p : raw) {
    const Eigen::Vector3d q = R * ((p - base) * plant.metres_per_unit);
    plant.points.push_back(q.cast<float>());
    plant.height_m = std::max(plant.height_m, q.z());
    plant.points_below_base += q.z() < -0.001;
  }
  plant.truth_labels = std::move(labels);
  return plant;
}

}  // namespace phenoarm::core
