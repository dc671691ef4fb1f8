// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/outlier_removal.h"

#include <algorithm>
#include <cmath>

#include "core/cloud_selection.h"
#include "core/point_grid.h"

namespace phenoarm::core {
namespace {

/// Grid cell for the k-nearest search: twice the distance to the 10th neighbour in a merged
/// SR4000 plant cloud at 0.8 m, so most queries end after the first shell (measured on a
/// V5 plant: 3 mm cells 6.8 ms, 5 mm 4.1 ms, 10 mm 3.1 ms, 20 mm 2.8 ms for 2000 points;
/// 10 mm keeps sparse clouds cheap too).
constexpr float kNeighbourCellM = 0.01f;

std::vector<std::size_t> finiteIndices(const MergedCloud& cloud) {
  std::vector<std::size_t> finite;
  finite.reserve(cloud.points_base.size());
  for (std::size_t i = 0; i < cloud.points_base.size(); ++i) {
    if (cloud.points_base[i].allFinite()) finite.push_back(i);
  }
  return finite;
}

OutlierResult finish(const MergedCloud& cloud, std::vector<std::uint8_t> keep,
                     OutlierResult result) {
  result.removed = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 0));
  result.cloud = selectPoints(cloud, keep);
  result.keep = std::move(keep);
  return result;
}

}  // namespace

FlyingPixelResult removeFlyingPixels(const Cloud& view, const FlyingPixelParams& params) {
  FlyingPixelResult result;
  result.cloud = view;
  const std::size_t n = view.points.size();
  result.keep.assign(n, 0);
  std::vector<std::uint8_t>& keep = result.keep;
  for (std::size_t i = 0; i < n; ++i) {
    const TofPoint& p = view.points[i];
    if (!p.valid()) continue;
    ++result.valid_in;
    if (view.has_amplitude && p.confidence < params.min_confidence) {
      ++result.low_confidence;
    } else {
      keep[i] = 1;
    }
  }
  const bool organised =
      view.isOrganised() && static_cast<std::size_t>(view.width) * view.height == n;
  if (!organised && params.min_support > 0 && n > 0) {
    result.warnings.push_back(
        "flying pixels: the view is not organised, only the confidence test was applied");
  }
  if (organised && params.min_support > 0) {
    // Support is counted among confident neighbours only: a chain of mixed pixels along a
    // leaf edge must not hold itself up.
    const std::vector<std::uint8_t> confident = keep;
    const int w = static_cast<int>(view.width);
    const int h = static_cast<int>(view.height);
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        const std::size_t i = static_cast<std::size_t>(row) * w + col;
        if (!confident[i]) continue;
        const TofPoint& p = view.points[i];
        // (max_jump_per_m * range)^2, without the square root.
        const float jump_per_m = static_cast<float>(params.max_jump_per_m);
        const float jump2 = jump_per_m * jump_per_m * (p.x * p.x + p.y * p.y + p.z * p.z);
        // Counting stops at min_support: only whether it is reached matters, and most pixels
        // (background surfaces) reach it at their first neighbour.
        int support = 0;
        for (int dr = -1; dr <= 1 && support < params.min_support; ++dr) {
          const int r = row + dr;
          if (r < 0 || r >= h) continue;
          for (int dc = -1; dc <= 1 && support < params.min_support; ++dc) {
            const int c = col + dc;
            if ((dr == 0 && dc == 0) || c < 0 || c >= w) continue;
            const std::size_t j = static_cast<std::size_t>(r) * w + c;
            if (!confident[j]) continue;
            const TofPoint& q = view.points[j];
            const float dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
            if (dx * dx + dy * dy + dz * dz < jump2) ++support;
          }
        }
        if (support < params.min_support) {
          keep[i] = 0;
          ++result.unsupported;
        }
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) result.cloud.points[i] = TofPoint{};
  }
  return result;
}

OutlierResult removeStatisticalOutliers(const MergedCloud& cloud,
                                        const StatisticalOutlierParams& params) {
  OutlierResult result;
  const int k = std::max(1, params.k);
  const std::vector<std::size_t> finite = finiteIndices(cloud);
  std::vector<std::uint8_t> keep(cloud.points_base.size(), 0);
  const std::size_t n = finite.size();
  if (n <= static_cast<std::size_t>(k)) {
    for (std::size_t i : finite) keep[i] = 1;
    if (n > 0) {
      result.warnings.push_back("statistical outliers: only " + std::to_string(n) +
                                " points for k = " + std::to_string(k) +
                                " neighbours; nothing removed");
    }
    return finish(cloud, std::move(keep), std::move(result));
  }
  const PointGrid grid(cloud.points_base, kNeighbourCellM);
  std::vector<double> mean_distance(n);
  std::vector<PointGrid::Neighbour> neighbours;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = finite[j];
    grid.kNearest(cloud.points_base[i], k, static_cast<int>(i), neighbours);
    double sum = 0;
    for (const auto& nb : neighbours) sum += std::sqrt(static_cast<double>(nb.first));
    mean_distance[j] = neighbours.empty() ? 0.0 : sum / static_cast<double>(neighbours.size());
  }
  double mean = 0, sq = 0;
  for (double d : mean_distance) {
    mean += d;
    sq += d * d;
  }
  mean /= static_cast<double>(n);
  const double variance =
      std::max(0.0, (sq - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1));
  result.mean_distance_m = mean;
  result.threshold_m = mean + params.std_multiplier * std::sqrt(variance);
  for (std::size_t j = 0; j < n; ++j) {
    if (mean_distance[j] <= result.threshold_m) keep[finite[j]] = 1;
  }
  return finish(cloud, std::move(keep), std::move(result));
}

OutlierResult removeRadiusOutliers(const MergedCloud& cloud, const RadiusOutlierParams& params) {
  OutlierResult result;
  result.mean_distance_m = result.threshold_m = params.radius_m;
  const std::vector<std::size_t> finite = finiteIndices(cloud);
  std::vector<std::uint8_t> keep(cloud.points_base.size(), 0);
  if (!(params.radius_m > 0) || finite.empty()) {
    for (std::size_t i : finite) keep[i] = 1;
    if (!(params.radius_m > 0))
      result.warnings.push_back("radius outliers: radius <= 0; nothing removed");
    return finish(cloud, std::move(keep), std::move(result));
  }
  const auto radius = static_cast<float>(params.radius_m);
  const PointGrid grid(cloud.points_base, radius);
  const int needed = std::max(0, params.min_neighbours);
  for (std::size_t i : finite) {
    if (grid.countWithin(cloud.points_base[i], radius, needed, static_cast<int>(i)) >= needed)
      keep[i] = 1;
  }
  return finish(cloud, std::move(keep), std::move(result));
}

}  // namespace phenoarm::core
