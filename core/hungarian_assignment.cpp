// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/hungarian_assignment.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace phenoarm::core {

std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weight) {
  const std::size_t rows = weight.size();
  if (rows == 0) return {};
  const std::size_t cols = weight.front().size();
  for (const auto& r : weight) {
    if (r.size() != cols)
      throw std::invalid_argument("maxWeightAssignment: rows of different lengths");
  }
  // Square cost matrix (padding with zero weight), minimised: cost = max - weight.
  const std::size_t n = std::max(rows, cols);
  double wmax = 0;
  for (const auto& r : weight) {
    for (double w : r) wmax = std::max(wmax, w);
  }
  const auto cost = [&](std::size_t i, std::size_t j) {
    return wmax - (i < rows && j < cols ? weight[i][j] : 0.0);
  };
  // 1-based potentials u (rows), v (columns); p[j] = row matched to column j (0: none).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> out(rows, -1);
  for (std::size_t j = 1; j <= n; ++j) {
    if (p[j] >= 1 && p[j] <= rows && j <= cols) out[p[j] - 1] = static_cast<int>(j - 1);
  }
  return out;
}

}  // namespace phenoarm::core
