// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/euclidean_clusters.h"

#include <algorithm>

#include "core/point_grid.h"

namespace phenoarm::core {

std::vector<std::vector<std::size_t>> euclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                        const std::vector<std::size_t>& subset,
                                                        double tolerance_m) {
  std::vector<Eigen::Vector3f> sub;
  sub.reserve(subset.size());
  for (std::size_t i : subset) sub.push_back(points[i]);
  const auto tol = static_cast<float>(tolerance_m);
  const PointGrid grid(sub, tol);
  std::vector<char> seen(sub.size(), 0);
  std::vector<std::vector<std::size_t>> clusters;
  std::vector<int> nb, stack;
  for (std::size_t s = 0; s < sub.size(); ++s) {
    if (seen[s]) continue;
    std::vector<std::size_t> cluster;
    stack.assign(1, static_cast<int>(s));
    seen[s] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      cluster.push_back(subset[static_cast<std::size_t>(i)]);
      grid.within(sub[static_cast<std::size_t>(i)], tol, nb);
      for (int j : nb) {
        if (!seen[static_cast<std::size_t>(j)]) {
          seen[static_cast<std::size_t>(j)] = 1;
          stack.push_back(j);
        }
      }
    }
    std::sort(cluster.begin(), cluster.end());
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace phenoarm::core
