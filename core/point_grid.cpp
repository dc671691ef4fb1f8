// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace phenoarm::core {

PointGrid::PointGrid(const std::vector<Eigen::Vector3f>& points, float cell_m)
    : points_(points), cell_(cell_m), inv_cell_(1.0f / cell_m) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(lo.x() <= hi.x())) return;  // no finite point
  for (;;) {
    lo_ = cellOf(lo);
    hi_ = cellOf(hi);
    const long columns =
        static_cast<long>(hi_.x() - lo_.x() + 1) * static_cast<long>(hi_.y() - lo_.y() + 1);
    if (columns <= kMaxColumns) break;
    cell_ *= 2.0f;  // a far outlier stretches the box: coarser cells, not a huge table
    inv_cell_ = 1.0f / cell_;
  }
  columns_y_ = hi_.y() - lo_.y() + 1;
  const std::size_t n_columns =
      static_cast<std::size_t>(hi_.x() - lo_.x() + 1) * static_cast<std::size_t>(columns_y_);
  struct Entry {
    std::size_t column;
    int z;
    int point;
    bool operator<(const Entry& o) const {
      return column != o.column ? column < o.column : z != o.z ? z < o.z : point < o.point;
    }
  };
  std::vector<Entry> entries;
  entries.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Eigen::Array3i c = cellOf(points[i]);
    entries.push_back({column(c.x(), c.y()), c.z(), static_cast<int>(i)});
  }
  std::sort(entries.begin(), entries.end());
  column_start_.assign(n_columns + 1, 0);
  order_.reserve(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i == 0 || entries[i].column != entries[i - 1].column || entries[i].z != entries[i - 1].z) {
      cell_z_.push_back(entries[i].z);
      cell_start_.push_back(static_cast<int>(i));
      ++column_start_[entries[i].column + 1];
    }
    order_.push_back(entries[i].point);
  }
  cell_start_.push_back(static_cast<int>(order_.size()));
  for (std::size_t c = 0; c < n_columns; ++c) column_start_[c + 1] += column_start_[c];
}

Eigen::Array3i PointGrid::cellOf(const Eigen::Vector3f& p) const {
  // Clamped so that a query far outside the box cannot overflow the cell arithmetic.
  return (p.array() * inv_cell_).floor().max(-1e8f).min(1e8f).cast<int>();
}

std::size_t PointGrid::column(int x, int y) const {
  return static_cast<std::size_t>(x - lo_.x()) * static_cast<std::size_t>(columns_y_) +
         static_cast<std::size_t>(y - lo_.y());
}

template <class F>
bool PointGrid::visitRing(const Eigen::Array3i& centre, int ring, F&& f) const {
  const Eigen::Array3i from = (centre - ring).max(lo_);
  const Eigen::Array3i to = (centre + ring).min(hi_);
  const auto visitRun = [&](int x, int y, int z0, int z1) {
    const std::size_t col = column(x, y);
    const auto first = cell_z_.begin() + column_start_[col];
    const auto last = cell_z_.begin() + column_start_[col + 1];
    for (auto it = std::lower_bound(first, last, z0); it != last && *it <= z1; ++it) {
      const auto c = static_cast<std::size_t>(it - cell_z_.begin());
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
        f(order_[static_cast<std::size_t>(k)]);
    }
  };
  for (int x = from.x(); x <= to.x(); ++x) {
    const bool x_edge = std::abs(x - centre.x()) == ring;
    for (int y = from.y(); y <= to.y(); ++y) {
      if (x_edge || std::abs(y - centre.y()) == ring) {
        if (from.z() <= to.z()) visitRun(x, y, from.z(), to.z());  // a whole column of the shell
      } else {
        // Inside the shell's x-y edges only its top and bottom cells are on the shell.
        for (const int z : {centre.z() - ring, centre.z() + ring}) {
          if (z >= from.z() && z <= to.z()) visitRun(x, y, z, z);
        }
      }
    }
  }
  // More rings are needed while the block does not yet cover every occupied cell.
  return ((centre - ring) > lo_).any() || ((centre + ring) < hi_).any();
}

int PointGrid::lastRing(float radius_m) const {
  return static_cast<int>(std::min(std::ceil(std::max(radius_m, 0.0f) * inv_cell_), 1e8f));
}

template <class Reset, class F, class Done>
void PointGrid::search(const Eigen::Vector3f& query, int last_ring, Reset&& reset, F&& offer,
                       Done&& done) const {
  const Eigen::Array3i c = cellOf(query);
  const Eigen::Array3i dims = hi_ - lo_ + 1;
  // Shells grow as ring^2 columns: in a sparse neighbourhood (a far outlier) checking every
  // point is cheaper, and the search switches to that once the columns outnumber the points.
  std::size_t columns = 0;
  for (int ring = 0; ring <= last_ring; ++ring) {
    columns += static_cast<std::size_t>(std::min(2 * ring + 1, dims.x())) *
               static_cast<std::size_t>(std::min(2 * ring + 1, dims.y()));
    if (columns > order_.size()) {
      reset();
      for (int i : order_) offer(i);
      return;
    }
    const bool more = visitRing(c, ring, offer);
    // Everything outside this ring's block is at least ring * cell away.
    if (!more || done(static_cast<float>(ring) * cell_)) return;
  }
}

int PointGrid::nearest(const Eigen::Vector3f& query, float max_distance_m, float& sq_distance,
                       int exclude) const {
  int best = -1;
  float best_sq = max_distance_m * max_distance_m;
  if (!order_.empty() && query.allFinite()) {
    const float limit_sq = best_sq;
    search(
        query, lastRing(max_distance_m),
        [&] {
          best = -1;
          best_sq = limit_sq;
        },
        [&](int i) {
          if (i == exclude) return;
          const float sq = (points_[static_cast<std::size_t>(i)] - query).squaredNorm();
          if (sq <= best_sq) {
            best_sq = sq;
            best = i;
          }
        },
        [&](float reach) { return best >= 0 && best_sq <= reach * reach; });
  }
  sq_distance = best_sq;
  return best;
}

void PointGrid::kNearest(const Eigen::Vector3f& query, int k, int exclude,
                         std::vector<Neighbour>& out) const {
  out.clear();
  if (k <= 0 || order_.empty() || !query.allFinite()) return;
  const auto size = static_cast<std::size_t>(k);
  search(
      query, std::numeric_limits<int>::max() - 1, [&] { out.clear(); },
      [&](int i) {
        if (i == exclude) return;
        const float sq = (points_[static_cast<std::size_t>(i)] - query).squaredNorm();
        if (out.size() < size) {
          out.emplace_back(sq, i);
          std::push_heap(out.begin(), out.end());
        } else if (sq < out.front().first) {
          std::pop_heap(out.begin(), out.end());
          out.back() = {sq, i};
          std::push_heap(out.begin(), out.end());
        }
      },
      [&](float reach) { return out.size() == size && out.front().first <= reach * reach; });
  std::sort_heap(out.begin(), out.end());
}

void PointGrid::within(const Eigen::Vector3f& query, float radius_m, std::vector<int>& out) const {
  out.clear();
  if (order_.empty() || !query.allFinite()) return;
  const float r2 = radius_m * radius_m;
  search(
      query, lastRing(radius_m), [&] { out.clear(); },
      [&](int i) {
        if ((points_[static_cast<std::size_t>(i)] - query).squaredNorm() <= r2) out.push_back(i);
      },
      [](float) { return false; });
}

int PointGrid::countWithin(const Eigen::Vector3f& query, float radius_m, int stop_at,
                           int exclude) const {
  if (order_.empty() || !query.allFinite() || stop_at <= 0) return 0;
  const float r2 = radius_m * radius_m;
  int count = 0;
  search(
      query, lastRing(radius_m), [&] { count = 0; },
      [&](int i) {
        if (i != exclude && count < stop_at &&
            (points_[static_cast<std::size_t>(i)] - query).squaredNorm() <= r2)
          ++count;
      },
      [&](float) { return count >= stop_at; });
  return count;
}

}  // namespace phenoarm::core
