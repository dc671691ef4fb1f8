// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace phenoarm::core {

/// Nearest-neighbour queries over a fixed point set: a uniform grid of cubic cells searched
/// in growing shells around the query's cell, so a query costs what its neighbourhood holds.
/// Storage: a dense table over the (x, y) columns of the bounding box, each column listing
/// its occupied cells by z, each cell its points; memory grows with the box's footprint, not
/// its volume (cells double when the footprint would exceed kMaxColumns). For the few
/// thousand points of a cropped seedling it beats a k-d tree severalfold (PCL's KdTreeFLANN
/// spends ~1.5 us a query here), and it keeps PCL out of the filters.
/// The grid keeps a reference to `points`: they must outlive it and stay unchanged.
/// Non-finite points are never returned. Queries are const and thread-safe.
class PointGrid {
 public:
  /// A squared distance and a point index, as kNearest returns them.
  using Neighbour = std::pair<float, int>;
  /// The most (x, y) columns the table holds (a 4 MB table).
  static constexpr long kMaxColumns = 1L << 20;

  /// Indexes `points` with cells of `cell_m` metres (> 0), best about the typical distance
  /// to the neighbours sought.
  PointGrid(const std::vector<Eigen::Vector3f>& points, float cell_m);

  /// Index of the point nearest to `query` within `max_distance_m`, other than `exclude`;
  /// -1 if there is none. `sq_distance` receives its squared distance.
  int nearest(const Eigen::Vector3f& query, float max_distance_m, float& sq_distance,
              int exclude = -1) const;

  /// The k points nearest to `query` other than `exclude`, nearest first, into `out`
  /// (fewer when the set has fewer).
  void kNearest(const Eigen::Vector3f& query, int k, int exclude,
                std::vector<Neighbour>& out) const;

  /// Indices of the points within `radius_m` of `query` (inclusive), in no particular order.
  void within(const Eigen::Vector3f& query, float radius_m, std::vector<int>& out) const;

  /// How many points other than `exclude` lie within `radius_m` of `query`, counting at most
  /// to `stop_at` (the search ends there).
  int countWithin(const Eigen::Vector3f& query, float radius_m, int stop_at,
                  int exclude = -1) const;

 private:
  Eigen::Array3i cellOf(const Eigen::Vector3f& p) const;
  /// The last shell a search within `radius_m` must visit.
  int lastRing(float radius_m) const;
  std::size_t column(int x, int y) const;
  /// Calls f(index) for every point in the cells at Chebyshev distance `ring` from `centre`;
  /// false when the ring lies wholly outside the occupied cells.
  template <class F>
  bool visitRing(const Eigen::Array3i& centre, int ring, F&& f) const;
  /// Offers the points shell by shell up to `last_ring` until done(reach) says the shells so
  /// far (reaching `reach` metres) settle the query; where that gets dearer than checking
  /// every point, calls reset() and offers all points instead.
  template <class Reset, class F, class Done>
  void search(const Eigen::Vector3f& query, int last_ring, Reset&& reset, F&& offer,
              Done&& done) const;

  const std::vector<Eigen::Vector3f>& points_;
  float cell_;
  float inv_cell_;
  Eigen::Array3i lo_ = Eigen::Array3i::Zero(),
                 hi_ = Eigen::Array3i::Constant(-1);  ///< occupied cells
  int columns_y_ = 0;
  std::vector<int> column_start_;  ///< per column, its first occupied cell; +1 end
  std::vector<int> cell_z_;        ///< per occupied cell (by column, then z), its z
  std::vector<int> cell_start_;    ///< per occupied cell, offset of its points in order_; +1 end
  std::vector<int> order_;         ///< point indices sorted by cell
};

}  // namespace phenoarm::core
