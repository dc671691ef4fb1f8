// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/neighbour_grid.h"

#include <algorithm>
#include <cmath>

namespace phenoarm::core {
namespace {

constexpr int kBias = 1 << 20;  // cell coordinates are offset into 21 unsigned bits each

int cellCoord(float v, float cell) { return static_cast<int>(std::floor(v / cell)); }

}  // namespace

std::uint64_t NeighbourGrid::keyOf(int ix, int iy, int iz) const {
  const auto u = [](int c) { return static_cast<std::uint64_t>(c + kBias) & 0x1FFFFFULL; };
  return (u(ix) << 42) | (u(iy) << 21) | u(iz);
}

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, float cell_m)
    : points_(points), cell_m_(cell_m) {
  std::vector<std::pair<std::uint64_t, int>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    keyed.emplace_back(keyOf(cellCoord(p.x(), cell_m), cellCoord(p.y(), cell_m), cellCoord(p.z(), cell_m)),
                       static_cast<int>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  order_.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      keys_.push_back(keyed[i].first);
      starts_.push_back(static_cast<int>(i));
    }
    order_.push_back(keyed[i].second);
  }
  starts_.push_back(static_cast<int>(keyed.size()));
}

template <class F>
void NeighbourGrid::visit(const Eigen::Vector3f& query, float radius_m, F&& f) const {
  if (!query.allFinite() || keys_.empty()) return;
  const float r2 = radius_m * radius_m;
  const int x0 = cellCoord(query.x() - radius_m, cell_m_), x1 = cellCoord(query.x() + radius_m, cell_m_);
  const int y0 = cellCoord(query.y() - radius_m, cell_m_), y1 = cellCoord(query.y() + radius_m, cell_m_);
  const int z0 = cellCoord(query.z() - radius_m, cell_m_), z1 = cellCoord(query.z() + radius_m, cell_m_);
  for (int ix = x0; ix <= x1; ++ix) {
    for (int iy = y0; iy <= y1; ++iy) {
      // Cells along z are adjacent in key order, so one binary search serves the column.
      const auto first = std::lower_bound(keys_.begin(), keys_.end(), keyOf(ix, iy, z0));
      for (auto it = first; it != keys_.end() && *it <= keyOf(ix, iy, z1); ++it) {
        const auto c = static_cast<std::size_t>(it - keys_.begin());
        for (int k = starts_[c]; k < starts_[c + 1]; ++k) {
          const int i = order_[k];
          if ((points_[i] - query).squaredNorm() <= r2) f(i);
        }
      }
    }
  }
}

void NeighbourGrid::radiusSearch(const Eigen::Vector3f& query, float radius_m, std::vector<int>& out) const {
  out.clear();
  visit(query, radius_m, [&out](int i) { out.push_back(i); });
}

int NeighbourGrid::countWithin(const Eigen::Vector3f& query, float radius_m) const {
  int n = 0;
  visit(query, radius_m, [&n](int) { ++n; });
  return n;
}

}  // namespace phenoarm::core
