// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/point_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

namespace phenoarm::core {
namespace {

/// 600 points: a dense 10 cm blob, a sparse 1 m shell around it, one point 50 m away and a NaN,
/// so the searches must cross many empty cells and skip what is not finite.
std::vector<Eigen::Vector3f> mixedPoints() {
  std::mt19937 rng(3);  // the sequence is fixed by the standard
  const auto u = [&] { return static_cast<float>(rng()) / 4294967296.0f - 0.5f; };
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < 500; ++i) p.emplace_back(0.1f * u(), 0.1f * u(), 0.1f * u());
  for (int i = 0; i < 98; ++i) p.emplace_back(2.0f * u(), 2.0f * u(), 2.0f * u());
  p.emplace_back(50.0f, 0.0f, 0.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  p.emplace_back(nan, 0.0f, 0.0f);
  return p;
}

/// The brute-force answer: squared distances and indices of every finite point but `exclude`,
/// nearest first.
std::vector<PointGrid::Neighbour> bruteForce(const std::vector<Eigen::Vector3f>& pts,
                                             const Eigen::Vector3f& q, int exclude) {
  std::vector<PointGrid::Neighbour> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (static_cast<int>(i) != exclude && pts[i].allFinite())
      all.emplace_back((pts[i] - q).squaredNorm(), static_cast<int>(i));
  }
  std::sort(all.begin(), all.end());
  return all;
}

TEST(PointGrid, KNearestMatchesBruteForce) {
  const std::vector<Eigen::Vector3f> pts = mixedPoints();
  const PointGrid grid(pts, 0.01f);
  std::vector<PointGrid::Neighbour> got;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {  // every finite point as a query
    grid.kNearest(pts[i], 10, static_cast<int>(i), got);
    const auto want = bruteForce(pts, pts[i], static_cast<int>(i));
    ASSERT_EQ(got.size(), 10u);
    for (std::size_t k = 0; k < 10; ++k)
      EXPECT_FLOAT_EQ(got[k].first, want[k].first) << i << " " << k;
  }
  // A query far outside every point still finds its neighbours, nearest first.
  grid.kNearest(Eigen::Vector3f(-30, 5, 5), 3, -1, got);
  const auto want = bruteForce(pts, Eigen::Vector3f(-30, 5, 5), -1);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(got[k].second, want[k].second);
}

TEST(PointGrid, KNearestReturnsFewerWhenTheSetIsSmall) {
  const std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  const PointGrid grid(pts, 0.01f);
  std::vector<PointGrid::Neighbour> got;
  grid.kNearest(pts[0], 10, 0, got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].second, 1);
  EXPECT_EQ(got[1].second, 2);
}

TEST(PointGrid, NearestWithinARadius) {
  const std::vector<Eigen::Vector3f> pts = mixedPoints();
  const PointGrid grid(pts, 0.005f);
  for (std::size_t i = 0; i + 1 < pts.size(); i += 7) {
    const Eigen::Vector3f q = pts[i] + Eigen::Vector3f(0.003f, -0.002f, 0.001f);
    const auto want = bruteForce(pts, q, -1);
    float sq = 0;
    const int got = grid.nearest(q, 0.02f, sq);
    if (want[0].first <= 0.02f * 0.02f) {
      EXPECT_EQ(got, want[0].second);
      EXPECT_FLOAT_EQ(sq, want[0].first);
    } else {
      EXPECT_EQ(got, -1);
    }
  }
  float sq = 0;
  EXPECT_EQ(grid.nearest(Eigen::Vector3f(50.0f, 0.0f, 0.0f), 0.01f, sq, 598),
            -1);  // itself excluded
  EXPECT_EQ(grid.nearest(Eigen::Vector3f(50.0f, 0.0f, 0.0f), 0.01f, sq), 598);
}

TEST(PointGrid, WithinAndCountWithinMatchBruteForce) {
  const std::vector<Eigen::Vector3f> pts = mixedPoints();
  const PointGrid grid(pts, 0.01f);
  std::vector<int> got;
  for (std::size_t i = 0; i < 500; i += 13) {
    const auto all = bruteForce(pts, pts[i], -1);
    const auto inside = static_cast<std::size_t>(
        std::count_if(all.begin(), all.end(),
                      [](const PointGrid::Neighbour& n) { return n.first <= 0.015f * 0.015f; }));
    grid.within(pts[i], 0.015f, got);
    EXPECT_EQ(got.size(), inside);
    // Counting stops at the bound; the point itself is excluded.
    EXPECT_EQ(grid.countWithin(pts[i], 0.015f, 1000, static_cast<int>(i)),
              static_cast<int>(inside) - 1);
    EXPECT_EQ(grid.countWithin(pts[i], 0.015f, 2, static_cast<int>(i)),
              std::min(2, static_cast<int>(inside) - 1));
  }
}

TEST(PointGrid, EmptyAndNonFiniteInputs) {
  const std::vector<Eigen::Vector3f> none;
  const PointGrid empty(none, 0.01f);
  float sq = 0;
  EXPECT_EQ(empty.nearest(Eigen::Vector3f::Zero(), 1.0f, sq), -1);
  std::vector<PointGrid::Neighbour> nb;
  empty.kNearest(Eigen::Vector3f::Zero(), 3, -1, nb);
  EXPECT_TRUE(nb.empty());
  const std::vector<Eigen::Vector3f> one{{0, 0, 0}};
  const PointGrid grid(one, 0.01f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(grid.nearest(Eigen::Vector3f(nan, 0, 0), 1.0f, sq), -1);
  EXPECT_EQ(grid.countWithin(Eigen::Vector3f(nan, 0, 0), 1.0f, 5), 0);
}

}  // namespace
}  // namespace phenoarm::core
