// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geodesic_distance.h"

#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "core/point_grid.h"

namespace phenoarm::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

RadiusGraph::RadiusGraph(const std::vector<Eigen::Vector3f>& points, double radius_m) : points_(points) {
  const auto radius = static_cast<float>(radius_m);
  const PointGrid grid(points, radius);
  start_.reserve(points.size() + 1);
  start_.push_back(0);
  std::vector<int> nb;
  for (std::size_t i = 0; i < points.size(); ++i) {
    grid.within(points[i], radius, nb);
    for (int j : nb) {
      if (static_cast<std::size_t>(j) != i) adj_.push_back(j);
    }
    start_.push_back(static_cast<int>(adj_.size()));
  }
}

void RadiusGraph::relax(std::vector<double>& g, const std::vector<int>& sources) const {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (int s : sources) heap.emplace(g[static_cast<std::size_t>(s)], s);
  while (!heap.empty()) {
    const auto [d, i] = heap.top();
    heap.pop();
    const auto ui = static_cast<std::size_t>(i);
    if (d > g[ui]) continue;
    for (const int* it = neighboursBegin(ui); it != neighboursEnd(ui); ++it) {
      const auto j = static_cast<std::size_t>(*it);
      const double nd = d + (points_[j] - points_[ui]).norm();
      if (nd < g[j]) {
        g[j] = nd;
        heap.emplace(nd, *it);
      }
    }
  }
}

std::vector<double> RadiusGraph::distances(std::vector<double> g, double max_gap_m) const {
  std::vector<int> sources;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g[i] < kInf) sources.push_back(static_cast<int>(i));
  }
  relax(g, sources);
  if (max_gap_m <= 0) return g;
  // Join cut-off parts one at a time, cheapest first; each join relaxes only from the new
  // point, so the cost grows with the number of parts, not of points.
  const auto gap = static_cast<float>(max_gap_m);
  std::vector<Eigen::Vector3f> reached_pts;
  std::vector<std::size_t> reached_idx;
  for (;;) {
    reached_pts.clear();
    reached_idx.clear();
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g[i] < kInf) {
        reached_pts.push_back(points_[i]);
        reached_idx.push_back(i);
      }
    }
    if (reached_pts.empty() || reached_pts.size() == g.size()) return g;
    const PointGrid grid(reached_pts, gap);
    std::vector<int> nb;
    double best = kInf;
    std::size_t best_u = g.size();
    for (std::size_t u = 0; u < g.size(); ++u) {
      if (g[u] < kInf || !points_[u].allFinite()) continue;
      grid.within(points_[u], gap, nb);
      for (int k : nb) {
        const std::size_t r = reached_idx[static_cast<std::size_t>(k)];
        const double cost = g[r] + (points_[u] - points_[r]).norm();
        if (cost < best) {
          best = cost;
          best_u = u;
        }
      }
    }
    if (best_u == g.size()) return g;
    g[best_u] = best;
    relax(g, {static_cast<int>(best_u)});
  }
}

std::vector<double> geodesicDistances(const std::vector<Eigen::Vector3f>& points, std::vector<double> seed_distance,
                                      double radius_m, double max_gap_m) {
  return RadiusGraph(points, radius_m).distances(std::move(seed_distance), max_gap_m);
}

}  // namespace phenoarm::core
