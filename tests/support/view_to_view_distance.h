// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "core/session.h"
#include "core/view_merge.h"

namespace phenoarm::testing {

// Points of view 0 hashed into cubes of the search radius, for nearest-neighbour queries.
class Grid {
 public:
  explicit Grid(double cell) : cell_(cell) {}
  void add(const Eigen::Vector3f& p) { cells_[key(p, 0, 0, 0)].push_back(p); }
  // Distance to the nearest stored point, or +inf beyond one cell.
  double nearest(const Eigen::Vector3f& p) const {
    double best = INFINITY;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key(p, dx, dy, dz));
          if (it == cells_.end()) continue;
          for (const Eigen::Vector3f& q : it->second) best = std::min(best, double((p - q).norm()));
        }
    return best <= cell_ ? best : INFINITY;
  }

 private:
  long long key(const Eigen::Vector3f& p, int dx, int dy, int dz) const {
    const auto c = [&](float v, int d) {
      return static_cast<long long>(std::floor(v / cell_)) + d;
    };
    return ((c(p.x(), dx) * 100003LL) + c(p.y(), dy)) * 100019LL + c(p.z(), dz);
  }
  double cell_;
  std::unordered_map<long long, std::vector<Eigen::Vector3f>> cells_;
};

/// How well a session's views agree: the median distance from the other views' points in the
/// crop box to view 0's nearest point, over the pairs closer than 50 mm (the overlap), metres.
/// Calibration tests compare it between sessions merged with different mountings.
inline double viewToViewDistance(const core::LoadedSession& session) {
  const core::MergedCloud cloud = core::mergeViews(session, {});
  const core::Workspace& w = session.manifest.workspace;
  const auto inBox = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3d d = p.cast<double>();
    return (d.array() >= w.crop_min_base.array()).all() &&
           (d.array() <= w.crop_max_base.array()).all();
  };
  Grid reference(0.05);
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i)
    if (cloud.view_index[i] == 0 && inBox(cloud.points_base[i]))
      reference.add(cloud.points_base[i]);
  std::vector<double> d;
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i) {
    if (cloud.view_index[i] == 0 || !inBox(cloud.points_base[i])) continue;
    const double n = reference.nearest(cloud.points_base[i]);
    if (std::isfinite(n)) d.push_back(n);
  }
  EXPECT_GT(d.size(), 500u) << "the views should overlap in the crop box";
  if (d.empty()) return INFINITY;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

}  // namespace phenoarm::testing
