// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::testing {

/// Analytic plant parts sampled as point clouds, base frame, metres, for tests whose
/// expected numbers follow from the geometry. Deterministic (seeded noise).

constexpr double kPiTest = 3.14159265358979323846;

/// Points on a vertical cylinder of `radius` from z0 to z1 around (cx, cy), every `step`
/// along the height and around the circumference, only on the half facing -x (where the
/// cameras of the station stand), with Gaussian noise of `sigma` along x.
inline std::vector<Eigen::Vector3f> cylinderFront(double cx, double cy, double radius, double z0, double z1,
                                                  double step, double sigma, std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Eigen::Vector3f> pts;
  const int around = std::max(4, static_cast<int>(std::ceil(kPiTest * radius / step)));
  for (double z = z0; z <= z1; z += step) {
    for (int k = 0; k <= around; ++k) {
      const double a = kPiTest / 2 + kPiTest * k / around;  // +y through -x to -y
      pts.emplace_back(static_cast<float>(cx + radius * std::cos(a) + (sigma > 0 ? noise(rng) : 0.0)),
                       static_cast<float>(cy + radius * std::sin(a)), static_cast<float>(z));
    }
  }
  return pts;
}

/// A ribbon leaf: its midrib leaves `base` at azimuth `azimuth` (atan2(y, x)) and curves in
/// that vertical plane along a circular arc of `length` whose tangent elevation falls from
/// `elevation0` to `elevation1`; sampled every `step` along and across a constant `width`.
/// The midrib is returned in `midrib` when given (every `step`).
inline std::vector<Eigen::Vector3f> ribbonLeaf(const Eigen::Vector3d& base, double azimuth, double elevation0,
                                               double elevation1, double length, double width, double step,
                                               double sigma = 0, std::vector<Eigen::Vector3d>* midrib = nullptr,
                                               std::uint32_t seed = 2) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector3d h(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Eigen::Vector3d side(-std::sin(azimuth), std::cos(azimuth), 0.0);
  std::vector<Eigen::Vector3f> pts;
  Eigen::Vector3d p = base;
  const int n = static_cast<int>(std::round(length / step));
  if (midrib) midrib->assign(1, base);
  for (int i = 0; i <= n; ++i) {
    if (i > 0) {
      const double e = elevation0 + (elevation1 - elevation0) * (i - 0.5) / n;
      p += (length / n) * (std::cos(e) * h + std::sin(e) * Eigen::Vector3d::UnitZ());
      if (midrib) midrib->push_back(p);
    }
    for (double u = -0.5 * width; u <= 0.5 * width + 1e-9; u += step) {
      const Eigen::Vector3d q = p + u * side + (sigma > 0 ? noise(rng) : 0.0) * Eigen::Vector3d::UnitZ();
      pts.push_back(q.cast<float>());
    }
  }
  return pts;
}

/// Arc length of a polyline.
inline double arcLength(const std::vector<Eigen::Vector3d>& line) {
  double len = 0;
  for (std::size_t i = 1; i < line.size(); ++i) len += (line[i] - line[i - 1]).norm();
  return len;
}

/// Appends `more` to `pts`.
inline void append(std::vector<Eigen::Vector3f>& pts, const std::vector<Eigen::Vector3f>& more) {
  pts.insert(pts.end(), more.begin(), more.end());
}

}  // namespace phenoarm::testing
