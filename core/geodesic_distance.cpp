// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geodesic_distance.h"

#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "core/neighbour_grid.h"

namespace phenoarm::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void relax(const std::vector<Eigen::Vector3f>& pts, const NeighbourGrid& grid, float radius, std::vector<double>& g) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (g[i] < kInf) heap.emplace(g[i], static_cast<int>(i));
  }
  std::vector<int> nb;
  while (!heap.empty()) {
    const auto [d, i] = heap.top();
    heap.pop();
    if (d > g[static_cast<std::size_t>(i)]) continue;
    grid.radiusSearch(pts[static_cast<std::size_t>(i)], radius, nb);
    for (int j : nb) {
      const double nd = d + (pts[static_cast<std::size_t>(j)] - pts[static_cast<std::size_t>(i)]).norm();
      if (nd < g[static_cast<std::size_t>(j)]) {
        g[static_cast<std::size_t>(j)] = nd;
        heap.emplace(nd, j);
      }
    }
  }
}

}  // namespace

std::vector<double> geodesicDistances(const std::vector<Eigen::Vector3f>& pts, std::vector<double> g, double radius_m,
                                      double max_gap_m) {
  const auto radius = static_cast<float>(radius_m);
  const NeighbourGrid grid(pts, radius);
  relax(pts, grid, radius, g);
  while (max_gap_m > 0) {
    double best = kInf;
    std::size_t best_u = pts.size();
    for (std::size_t u = 0; u < pts.size(); ++u) {
      if (g[u] < kInf || !pts[u].allFinite()) continue;
      for (std::size_t r = 0; r < pts.size(); ++r) {
        if (g[r] == kInf) continue;
        const double gap = (pts[u] - pts[r]).norm();
        if (gap <= max_gap_m && g[r] + gap < best) {
          best = g[r] + gap;
          best_u = u;
        }
      }
    }
    if (best_u == pts.size()) break;
    g[best_u] = best;
    relax(pts, grid, radius, g);
  }
  return g;
}

}  // namespace phenoarm::core
