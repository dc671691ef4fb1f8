// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <vector>

/// Which leaf is which across the sampling days of one plant.
namespace phenoarm::core {

/// One day's leaves of a plant, bottom to top (the pipeline's numbering): each leaf's azimuth
/// in degrees, unknown when it could not be measured.
struct DayLeaves {
  std::vector<std::optional<double>> azimuth_deg;
};

/// Costs of the day-to-day alignment, in units of "90 degrees of azimuth disagreement".
struct LeafTrackingParams {
  /// A known leaf not found on a day (occluded, merged, missed). Maize leaves alternate by
  /// about 180 degrees, so neighbours cost 2 and a skip (this + a new leaf) is cheaper.
  double missed_cost = 0.6;
  /// A leaf seen for the first time below or between known leaves (a leaf missed before).
  double inserted_cost = 0.6;
  /// A leaf seen for the first time above every known leaf: the new leaf out of the whorl,
  /// which growth makes expected.
  double new_top_cost = 0.2;
  /// Matching two leaves of which at least one has no azimuth.
  double unknown_azimuth_cost = 0.5;
};

/// Leaf identities over days.
struct LeafTracks {
  /// identity[d][k]: the identity (1 = lowest) of leaf k (bottom-to-top index k + 1) of day d.
  std::vector<std::vector<int>> identity;
  int count = 0;  ///< identities in all
};

/// Gives each leaf of each day an identity that stays the same across days: days in sampling
/// order, each aligned with the leaves known so far by an order-preserving alignment (leaves do
/// not swap places on the stem) whose matching cost is the azimuth difference / 90 degrees
/// against the identity's last seen azimuth. Unmatched leaves become new identities where they
/// fall in the order, and identities are numbered bottom to top (1 = lowest), so a plant whose
/// leaves are all found every day keeps the pipeline's own numbering.
LeafTracks trackLeafIdentities(const std::vector<DayLeaves>& days, const LeafTrackingParams& params = {});

}  // namespace phenoarm::core
