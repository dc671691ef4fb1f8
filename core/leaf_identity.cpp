// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_identity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace phenoarm::core {
namespace {

double azimuthCost(const std::optional<double>& a, const std::optional<double>& b,
                   const LeafTrackingParams& params) {
  if (!a || !b) return params.unknown_azimuth_cost;
  double d = std::fmod(std::abs(*a - *b), 360.0);
  if (d > 180.0) d = 360.0 - d;
  return d / 90.0;
}

enum class Step { None, Match, Missed, Inserted };

}  // namespace

LeafTracks trackLeafIdentities(const std::vector<DayLeaves>& days, const LeafTrackingParams& params) {
  std::vector<std::optional<double>> last_azimuth;  // per track (by creation)
  std::vector<int> order;                           // tracks bottom to top
  std::vector<std::vector<int>> track_of(days.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();

  for (std::size_t d = 0; d < days.size(); ++d) {
    const auto& leaves = days[d].azimuth_deg;
    const std::size_t n = order.size(), m = leaves.size();
    // cost[i][j]: best alignment of the lowest i known tracks with the lowest j leaves.
    std::vector<std::vector<double>> cost(n + 1, std::vector<double>(m + 1, kInf));
    std::vector<std::vector<Step>> step(n + 1, std::vector<Step>(m + 1, Step::None));
    cost[0][0] = 0;
    for (std::size_t i = 0; i <= n; ++i) {
      for (std::size_t j = 0; j <= m; ++j) {
        if (i > 0 && j > 0) {
          const double c = cost[i - 1][j - 1] + azimuthCost(last_azimuth[order[i - 1]], leaves[j - 1], params);
          if (c < cost[i][j]) cost[i][j] = c, step[i][j] = Step::Match;
        }
        if (i > 0 && cost[i - 1][j] + params.missed_cost < cost[i][j])
          cost[i][j] = cost[i - 1][j] + params.missed_cost, step[i][j] = Step::Missed;
        if (j > 0) {
          const double insert = i == n ? params.new_top_cost : params.inserted_cost;
          if (cost[i][j - 1] + insert < cost[i][j]) cost[i][j] = cost[i][j - 1] + insert, step[i][j] = Step::Inserted;
        }
      }
    }
    // Walk back from the top, building the new order top-down.
    std::vector<int> merged;
    track_of[d].assign(m, -1);
    std::size_t i = n, j = m;
    while (i > 0 || j > 0) {
      switch (step[i][j]) {
        case Step::Match:
          merged.push_back(order[i - 1]);
          track_of[d][j - 1] = order[i - 1];
          last_azimuth[order[i - 1]] = leaves[j - 1] ? leaves[j - 1] : last_azimuth[order[i - 1]];
          --i, --j;
          break;
        case Step::Missed:
          merged.push_back(order[i - 1]);
          --i;
          break;
        case Step::Inserted:
        case Step::None:  // unreachable: every cell but [0][0] has a step
          last_azimuth.push_back(leaves[j - 1]);
          merged.push_back(static_cast<int>(last_azimuth.size()) - 1);
          track_of[d][j - 1] = merged.back();
          --j;
          break;
      }
    }
    std::reverse(merged.begin(), merged.end());
    order = std::move(merged);
  }

  // Identities bottom to top.
  std::vector<int> identity_of_track(last_azimuth.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) identity_of_track[order[k]] = static_cast<int>(k) + 1;
  LeafTracks tracks;
  tracks.count = static_cast<int>(order.size());
  for (const auto& day : track_of) {
    std::vector<int> ids;
    for (const int track : day) ids.push_back(identity_of_track[track]);
    tracks.identity.push_back(std::move(ids));
  }
  return tracks;
}

}  // namespace phenoarm::core
