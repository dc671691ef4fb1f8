// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/stem_leaf_segmentation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <tuple>
#include <map>

#include <Eigen/Eigenvalues>

#include "core/euclidean_clusters.h"
#include "core/geodesic_branches.h"
#include "core/point_grid.h"
#include "core/types.h"

namespace phenoarm::core {
namespace {

using Indices = std::vector<std::size_t>;

constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void finishLabels(const std::vector<Eigen::Vector3f>& pts, const std::vector<char>& is_trusted,
                  StemLeafSegmentation& out) {
  out.labels.assign(pts.size(), kLabelBackground);
  for (std::size_t i : out.stem_points) out.labels[i] = kLabelStem;
  for (const SegmentedLeaf& leaf : out.leaves) {
    for (std::size_t i : leaf.points) out.labels[i] = leafLabel(leaf.index);
  }
  // Untrusted points take the label of their nearest labelled trusted point within 1 cm.
  std::vector<Eigen::Vector3f> lab_pts;
  std::vector<std::uint32_t> lab;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (is_trusted[i] && out.labels[i] != kLabelBackground) {
      lab_pts.push_back(pts[i]);
      lab.push_back(out.labels[i]);
    }
  }
  if (lab_pts.empty()) return;
  constexpr float kReach = 0.01f;
  const PointGrid grid(lab_pts, kReach);
  std::vector<int> nb;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (is_trusted[i] || !pts[i].allFinite() || pts[i].z() < out.soil_height_m) continue;
    grid.within(pts[i], kReach, nb);
    float best = 1e9f;
    for (int j : nb) {
      const float d = (lab_pts[static_cast<std::size_t>(j)] - pts[i]).squaredNorm();
      if (d < best) {
        best = d;
        out.labels[i] = lab[static_cast<std::size_t>(j)];
      }
    }
  }
}

void orderLeaves(StemLeafSegmentation& out) {
  std::stable_sort(out.leaves.begin(), out.leaves.end(), [](const SegmentedLeaf& a, const SegmentedLeaf& b) {
    if (a.whorl != b.whorl) return b.whorl;
    return a.base_base.z() < b.base_base.z();
  });
  for (std::size_t k = 0; k < out.leaves.size(); ++k) out.leaves[k].index = static_cast<int>(k) + 1;
}

void clusterAllAsLeaves(const std::vector<Eigen::Vector3f>& pts, const Indices& subset, const SegmentationParams& p,
                        std::size_t min_points, StemLeafSegmentation& out) {
  for (Indices& cl : euclideanClusters(pts, subset, p.cluster_tolerance_m)) {
    if (cl.size() < min_points) continue;
    SegmentedLeaf leaf;
    double best = 1e9;
    for (std::size_t i : cl) {
      const double d = out.stem ? out.stem->distance(pts[i].cast<double>()) : pts[i].z();
      if (d < best) {
        best = d;
        leaf.base_base = pts[i].cast<double>();
      }
    }
    leaf.points = std::move(cl);
    out.leaves.push_back(std::move(leaf));
  }
}

/// Thesis: densest column of the horizontal density histograms is the stem, from the soil to
/// its highest point; Euclidean clusters of the rest are the leaves.
void segmentThesis(const std::vector<Eigen::Vector3f>& pts, const Indices& trusted, const SegmentationParams& p,
                   StemLeafSegmentation& out) {
  const auto peak = [&](int axis) {
    float lo = 1e9f, hi = -1e9f;
    for (std::size_t i : trusted) {
      lo = std::min(lo, pts[i][axis]);
      hi = std::max(hi, pts[i][axis]);
    }
    const int bins = std::max(1, static_cast<int>((hi - lo) / p.thesis_bin_m) + 1);
    std::vector<double> h(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t i : trusted) {
      h[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((pts[i][axis] - lo) / p.thesis_bin_m)))] += 1;
    }
    int best = 0;
    double best_v = -1;
    for (int b = 0; b < bins; ++b) {
      const auto at = [&](int k) { return k >= 0 && k < bins ? h[static_cast<std::size_t>(k)] : 0.0; };
      const double v = at(b) + 0.5 * (at(b - 1) + at(b + 1));
      if (v > best_v) {
        best_v = v;
        best = b;
      }
    }
    return lo + (best + 0.5) * p.thesis_bin_m;
  };
  const double x0 = peak(0), y0 = peak(1);
  Indices rest;
  for (std::size_t i : trusted) {
    const bool in = std::abs(pts[i].x() - x0) <= p.thesis_stem_half_width_m &&
                    std::abs(pts[i].y() - y0) <= p.thesis_stem_half_width_m;
    (in ? out.stem_points : rest).push_back(i);
  }
  if (out.stem_points.size() < 3) {
    out.warnings.push_back("thesis segmentation: no stem column found in the density histograms");
    out.stem_points.clear();
    clusterAllAsLeaves(pts, trusted, p, p.thesis_min_cluster_points, out);
    return;
  }
  StemAxis axis;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double top = -1e9;
  for (std::size_t i : out.stem_points) {
    c += pts[i].head<2>().cast<double>();
    top = std::max(top, static_cast<double>(pts[i].z()));
  }
  c /= static_cast<double>(out.stem_points.size());
  std::vector<double> r;
  for (std::size_t i : out.stem_points) r.push_back((pts[i].head<2>().cast<double>() - c).norm());
  axis.point_base = Eigen::Vector3d(c.x(), c.y(), out.soil_height_m);
  axis.radius_m = std::max(p.trunk.min_radius_m, median(r));
  out.stem = axis;
  out.stem_top_z = top;
  clusterAllAsLeaves(pts, rest, p, p.thesis_min_cluster_points, out);
}

/// Weight of height against distance from the trunk when choosing where a cluster touches
/// it: part of the whorl leaf can hug the trunk all along its height, and rooting there
/// would hide where the cluster branches.
constexpr double kRootHeightWeight = 0.5;

/// Per point of `cluster`: horizontal distance from the trunk plus kRootHeightWeight times
/// the height above the cluster's lowest point; smallest at its lowest contact with the trunk.
std::vector<double> contactScore(const std::vector<Eigen::Vector3f>& pts, const Indices& cluster, const StemTrunk& trunk) {
  float zmin = 1e9f;
  for (std::size_t i : cluster) zmin = std::min(zmin, pts[i].z());
  std::vector<double> s;
  s.reserve(cluster.size());
  for (std::size_t i : cluster) s.push_back(trunk.distance(pts[i]) + kRootHeightWeight * (pts[i].z() - zmin));
  return s;
}


/// A leaf cluster around the trunk, with where and how it leaves the stem.
struct Candidate {
  Indices points;
  LeafMidrib midrib;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  double first_elevation = 0;  ///< of the skeleton's first 15 mm
  double chord_elevation = 0;  ///< of the base-to-tip chord
  double nearest = 0;          ///< smallest horizontal distance from the trace
  double reach = 0;            ///< largest horizontal distance from the trace
  double bottom = 0;           ///< height of the lowest point
  bool steep = false;
  bool whorl = false;
};

/// Joins the pieces of leaves that an occluder or a thin stretch cut apart: a group that is
/// small or does not touch the trunk joins the group nearest to it when the gap is under
/// fragment_gap_m and does not cross the trunk (two leaves on opposite sides of the stem
/// stay apart); two groups that are both whole leaves never join. Closest gaps first.
void mergeFragments(const std::vector<Eigen::Vector3f>& pts, const StemTrunk& trunk, const SegmentationParams& p,
                    std::vector<Indices>& clusters) {
  std::vector<Eigen::Vector3f> all;
  std::vector<std::size_t> owner, point;
  std::vector<std::size_t> size(clusters.size());
  std::vector<double> nearest(clusters.size(), 1e9);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    size[c] = clusters[c].size();
    for (std::size_t i : clusters[c]) {
      all.push_back(pts[i]);
      owner.push_back(c);
      point.push_back(i);
      nearest[c] = std::min(nearest[c], trunk.distance(pts[i]));
    }
  }
  const auto isFragment = [&](std::size_t g) {
    return size[g] < p.fragment_max_points || nearest[g] > trunk.radius + p.max_attach_gap_m;
  };
  const auto azimuth = [&](std::size_t i) {
    const Eigen::Vector2d d = pts[i].head<2>().cast<double>() - trunk.at(pts[i].z());
    return std::atan2(d.y(), d.x());
  };
  // The smallest admissible gap between each pair of clusters, one of them a fragment.
  std::map<std::pair<std::size_t, std::size_t>, double> gaps;
  const auto gap = static_cast<float>(p.fragment_gap_m);
  const PointGrid grid(all, gap);
  std::vector<int> nb;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (!isFragment(owner[k])) continue;
    grid.within(all[k], gap, nb);
    for (int j : nb) {
      const auto jj = static_cast<std::size_t>(j);
      if (owner[jj] == owner[k]) continue;
      const double turn = std::abs(std::remainder(azimuth(point[k]) - azimuth(point[jj]), 2 * kPi));
      const bool far_out = trunk.distance(pts[point[k]]) > 0.03 && trunk.distance(pts[point[jj]]) > 0.03;
      if (turn > 0.5 * kPi && !far_out) continue;
      const auto key = std::minmax(owner[k], owner[jj]);
      const double d = (all[jj] - all[k]).norm();
      auto it = gaps.find(key);
      if (it == gaps.end() || d < it->second) gaps[key] = d;
    }
  }
  std::vector<std::tuple<double, std::size_t, std::size_t>> order;
  for (const auto& [key, d] : gaps) order.emplace_back(d, key.first, key.second);
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> group(clusters.size());
  std::iota(group.begin(), group.end(), 0);
  const auto find = [&](std::size_t c) {
    while (group[c] != c) c = group[c] = group[group[c]];
    return c;
  };
  for (const auto& [d, a, b] : order) {
    const std::size_t ga = find(a), gb = find(b);
    if (ga == gb || (!isFragment(ga) && !isFragment(gb))) continue;
    group[ga] = gb;
    size[gb] += size[ga];
    nearest[gb] = std::min(nearest[gb], nearest[ga]);
  }
  std::vector<Indices> merged(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    Indices& m = merged[find(c)];
    m.insert(m.end(), clusters[c].begin(), clusters[c].end());
  }
  clusters.clear();
  for (Indices& m : merged) {
    if (!m.empty()) clusters.push_back(std::move(m));
  }
}

/// Traces the candidate's midrib once (rooted against the first axis, or the final one for a
/// first leaf found after the passes); rootCandidate then completes it against each axis.
void traceCandidate(const std::vector<Eigen::Vector3f>& pts, const StemAxis& axis, const SegmentationParams& p,
                    Candidate& c) {
  std::vector<Eigen::Vector3f> lp;
  lp.reserve(c.points.size());
  for (std::size_t i : c.points) lp.push_back(pts[i]);
  LeafBaseHint hint;
  hint.stem = axis;
  auto midrib = traceLeafMidrib(lp, hint, p.skeleton);
  if (midrib) c.midrib = std::move(*midrib);
}

/// Roots the candidate at the stem: its skeleton's base (extended to the stem surface) and
/// the elevations that tell a collared leaf from the whorl leaning out of the trunk.
void rootCandidate(const std::vector<Eigen::Vector3f>& pts, const StemAxis& axis, const SegmentationParams& p,
                   Candidate& c) {
  if (c.midrib.polyline_base.size() < 2) {
    c.base = pts[c.points.front()].cast<double>();
    return;
  }
  LeafBaseHint hint;
  hint.stem = axis;
  const LeafSkeleton skel = completeLeafSkeleton(c.midrib, hint, p.skeleton);
  const std::vector<Eigen::Vector3d>& poly = skel.polyline_base;
  c.base = poly.front();
  const auto elevation = [](const Eigen::Vector3d& d) { return std::atan2(d.z(), d.head<2>().norm()); };
  c.first_elevation = elevation(pointAtArc(poly, 0.015) - poly.front());
  c.chord_elevation = elevation(poly.back() - poly.front());
  // The chord tells them apart best: a whorl leaf rises at 66 deg or more from base to tip,
  // the top collared leaf at 55 deg or less; the first part of either is noisy.
  c.steep = c.chord_elevation >= p.whorl_min_elevation_rad;
}

/// A long leaf whose base is hidden (its nearest point is farther from the trunk than
/// max_attach_gap_m) does not set the top collar, yet often is the top collared leaf: then
/// the collar found is the leaf below, and the stem short by a whole internode. Its collar
/// lies below where its traced midrib starts, by the hidden horizontal stretch times the tangent of
/// detached_insertion_elevation_rad (a leaf leaves the stem at least as steeply as it
/// continues, so this is below the straight extension along its first direction). The top
/// collar rises to the highest such estimate that lies above it; it never falls.
void raiseCollarForDetachedLeaves(const std::vector<Candidate>& cands, const StemAxis& axis, const StemTrunk& trunk,
                                  const SegmentationParams& p, double& top_collar) {
  if (p.detached_insertion_elevation_rad <= 0) return;
  for (const Candidate& c : cands) {
    const bool detached = c.nearest > trunk.radius + p.max_attach_gap_m;
    if (!detached || c.steep || c.reach - trunk.radius < p.min_collar_reach_m || c.midrib.polyline_base.size() < 2) continue;
    const Eigen::Vector3d& start = c.midrib.polyline_base.front();
    const double hidden = std::max(0.0, axis.distance(start) - axis.radius_m);
    const double collar = std::min(c.base.z(), start.z() - hidden * std::tan(p.detached_insertion_elevation_rad));
    top_collar = std::max(top_collar, collar);
  }
}

/// A cluster touching the trunk that falls short of a leaf's reach only (it is big enough
/// otherwise), with fragment_max_points points that reach min_bottom_leaf_reach_m beyond the
/// trunk, and that stays clear of the soil (what reaches down to within cluster_tolerance_m of
/// the soil cut is the stem's foot with soil clutter): it may be the first leaf.
bool maybeFirstLeaf(const Candidate& c, double trunk_radius, double soil_height_m, const SegmentationParams& p) {
  return p.min_bottom_leaf_reach_m > 0 && c.points.size() >= std::max(p.fragment_max_points, p.min_leaf_points) &&
         c.reach - trunk_radius >= p.min_bottom_leaf_reach_m &&
         c.bottom > soil_height_m + p.soil_margin_m + p.cluster_tolerance_m;
}

/// Of the clusters held back as too short to be a leaf (`short_clusters`: see
/// min_bottom_leaf_reach_m), those whose lowest point lies below the base of every candidate
/// (leaf, whorl piece or detached blade) become candidates: the stem is bare below the first
/// leaf, so what sticks out there is that leaf, short and young. They come after the top
/// collar is set and never set it. The others go back to the column.
void promoteFirstLeaves(const std::vector<Eigen::Vector3f>& pts, const StemAxis& axis, const SegmentationParams& p,
                        std::vector<Candidate> short_clusters, std::vector<Candidate>& cands, Indices& column) {
  double lowest_base = 1e9;
  for (const Candidate& c : cands) lowest_base = std::min(lowest_base, c.base.z());
  for (Candidate& c : short_clusters) {
    // Without a leaf nothing tells where the bare stem ends.
    if (!cands.empty() && c.bottom < lowest_base) {
      traceCandidate(pts, axis, p, c);
      rootCandidate(pts, axis, p, c);
      cands.push_back(std::move(c));
    } else {
      column.insert(column.end(), c.points.begin(), c.points.end());
    }
  }
}

/// The whorl as one leaf, or as several where its geodesic skeleton from the top collar forks
/// into side branches that grow min_branch_m beyond the fork and hold fragment_max_points
/// points: the unfolding leaf and, beside its tip, the next one's (a grower counts both).
std::vector<SegmentedLeaf> splitWhorl(const std::vector<Eigen::Vector3f>& pts, SegmentedLeaf whorl, double top_collar,
                                      const SegmentationParams& p) {
  std::vector<Eigen::Vector3f> wp;
  std::vector<double> height;
  for (std::size_t i : whorl.points) {
    wp.push_back(pts[i]);
    height.push_back(pts[i].z() - top_collar);
  }
  // The main branch comes first; smaller side branches stay with it.
  SegmentedLeaf shell = whorl;
  shell.points.clear();
  std::vector<SegmentedLeaf> leaves(1, shell);
  for (const auto& part : splitGeodesicBranches(wp, height, p.branches)) {
    const bool own = !leaves[0].points.empty() && part.size() >= p.fragment_max_points;
    if (own) leaves.push_back(shell);
    Indices& into = leaves[own ? leaves.size() - 1 : 0].points;
    for (std::size_t k : part) into.push_back(whorl.points[k]);
  }
  if (leaves.size() < 2) return {std::move(whorl)};
  return leaves;
}

/// The leaf whose lower part the trunk column took, where the whorl (the column above the
/// top collar, with the steep clusters leaning out of it) is only a sliver of that leaf: its
/// highest point and at least half its points lie within the cluster linkage of the leaf,
/// and it holds under whorl_sliver_max_share of the leaf's point count. This happens where
/// the youngest leaf has already opened and rises steeply from the top of the column: then
/// there is no whorl of its own. Null otherwise: a whorl of its own rises free of the
/// leaves at its tip, or has more points.
SegmentedLeaf* leafWhoseLowerPartIsTheWhorl(const std::vector<Eigen::Vector3f>& pts, const SegmentedLeaf& whorl,
                                            const SegmentationParams& p, std::vector<SegmentedLeaf>& leaves) {
  if (p.whorl_sliver_max_share <= 0 || leaves.empty() || whorl.points.empty()) return nullptr;
  std::vector<Eigen::Vector3f> leaf_pts;
  std::vector<std::size_t> owner;
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    for (std::size_t i : leaves[k].points) {
      leaf_pts.push_back(pts[i]);
      owner.push_back(k);
    }
  }
  const auto reach = static_cast<float>(p.cluster_tolerance_m);
  const PointGrid grid(leaf_pts, reach);
  const std::size_t none = leaves.size();
  const auto leafAgainst = [&](std::size_t i) {
    float d2 = 0;
    const int j = grid.nearest(pts[i], reach, d2);
    return j < 0 ? none : owner[static_cast<std::size_t>(j)];
  };
  std::size_t top = whorl.points.front();
  for (std::size_t i : whorl.points) {
    if (pts[i].z() > pts[top].z()) top = i;
  }
  const std::size_t leaf = leafAgainst(top);
  if (leaf == none) return nullptr;
  std::size_t against = 0;
  for (std::size_t i : whorl.points) against += leafAgainst(i) == leaf;
  const bool mostly_against = 2 * against >= whorl.points.size();
  const bool sliver = static_cast<double>(whorl.points.size()) <
                      p.whorl_sliver_max_share * static_cast<double>(leaves[leaf].points.size());
  return mostly_against && sliver ? &leaves[leaf] : nullptr;
}

/// Robust: trunk trace, leaf clusters rooted by their skeletons, top collar, whorl.
void segmentRobust(const std::vector<Eigen::Vector3f>& pts, const Indices& trusted, const Indices& mixed,
                   const SegmentationParams& p, StemLeafSegmentation& out) {
  const double soil = out.soil_height_m;
  const std::optional<StemAxis> ransac = findStemAxis(pts, trusted, soil, p.trunk);
  StemTrunk trunk;
  if (ransac) trunk = traceStemTrunk(pts, trusted, *ransac, p.trunk);
  if (!ransac || trunk.z.size() < 3) {
    out.warnings.push_back("robust segmentation: no near-vertical stem found; all points clustered as leaves");
    clusterAllAsLeaves(pts, trusted, p, p.min_detached_leaf_points, out);
    return;
  }
  Indices column, rest;
  for (std::size_t i : trusted) (trunk.contains(pts[i], p.trunk.slice_m) ? column : rest).push_back(i);

  // Clusters holding two organs (the whorl and the top collared leaf leave the stem
  // together; touching blades) split where their geodesic skeleton branches.
  std::vector<Indices> clusters;
  for (Indices& cl : euclideanClusters(pts, rest, p.cluster_tolerance_m)) {
    if (cl.size() < 2 * p.branches.min_points) {
      clusters.push_back(std::move(cl));
      continue;
    }
    std::vector<Eigen::Vector3f> cp;
    for (std::size_t i : cl) cp.push_back(pts[i]);
    const std::vector<double> rd = contactScore(pts, cl, trunk);
    for (const auto& part : splitGeodesicBranches(cp, rd, p.branches)) {
      Indices sub;
      for (std::size_t k : part) sub.push_back(cl[k]);
      clusters.push_back(std::move(sub));
    }
  }
  mergeFragments(pts, trunk, p, clusters);
  std::vector<Candidate> cands, short_attached;
  for (Indices& cl : clusters) {
    Candidate c;
    c.nearest = 1e9;
    c.bottom = 1e9;
    for (std::size_t i : cl) {
      const double d = trunk.distance(pts[i]);
      c.reach = std::max(c.reach, d);
      c.nearest = std::min(c.nearest, d);
      c.bottom = std::min(c.bottom, static_cast<double>(pts[i].z()));
    }
    c.points = std::move(cl);
    // Too small or too short to be a blade: the trunk's ragged edge, or noise; a small piece
    // away from the stem (a tip cut off by a gap) cannot be told from noise either.
    const bool attached = c.nearest <= trunk.radius + p.max_attach_gap_m;
    if (c.points.size() < p.min_leaf_points || c.reach - trunk.radius < p.min_leaf_reach_m ||
        (!attached && c.points.size() < p.min_detached_leaf_points)) {
      if (c.nearest > trunk.radius + p.cluster_tolerance_m) continue;
      if (maybeFirstLeaf(c, trunk.radius, soil, p)) {
        // Held out of the stem's fit until the leaves' bases tell where the bare stem ends.
        short_attached.push_back(std::move(c));
      } else {
        column.insert(column.end(), c.points.begin(), c.points.end());
      }
      continue;
    }
    cands.push_back(std::move(c));
  }

  // Two passes: an axis through the whole trace roots the leaves; the top collar they give
  // bounds the stem, whose own axis then roots them again.
  // The lower trace is stem (the whorl above it may lean); its axis roots the first pass.
  const double lower = trunk.z.front() + 0.4 * (trunk.z.back() - trunk.z.front());
  Indices low;
  for (std::size_t i : column) {
    if (pts[i].z() <= lower) low.push_back(i);
  }
  std::optional<StemAxis> axis = fitStemAxis(pts, low, trunk, trunk.z.front(), lower, soil, p.trunk);
  if (!axis) axis = ransac;
  for (Candidate& c : cands) traceCandidate(pts, *axis, p, c);
  double top_collar = -1e9;
  for (int pass = 0; pass < 2; ++pass) {
    top_collar = -1e9;
    for (Candidate& c : cands) {
      rootCandidate(pts, *axis, p, c);
      if (!c.steep && c.nearest <= trunk.radius + p.max_attach_gap_m && c.reach - trunk.radius >= p.min_collar_reach_m) {
        top_collar = std::max(top_collar, c.base.z());
      }
    }
    if (top_collar < soil) break;
    // The stem's radius from its points away from the collars, where leaf bases widen it.
    Indices stem;
    for (std::size_t i : column) {
      if (pts[i].z() > top_collar) continue;
      bool at_collar = false;
      for (const Candidate& c : cands) at_collar = at_collar || std::abs(pts[i].z() - c.base.z()) < 0.008;
      if (!at_collar) stem.push_back(i);
    }
    auto refit = fitStemAxis(pts, stem, trunk, trunk.z.front(), top_collar, soil, p.trunk);
    if (!refit) break;
    // Too little stem below the collar to measure its width: keep the first estimate.
    if (refit->radius_m <= p.trunk.min_radius_m) refit->radius_m = axis->radius_m;
    axis = refit;
  }
  raiseCollarForDetachedLeaves(cands, *axis, trunk, p, top_collar);
  // After the top collar is set: a short first leaf never sets it.
  promoteFirstLeaves(pts, *axis, p, std::move(short_attached), cands, column);
  out.stem = axis;
  if (top_collar < soil) {
    top_collar = trunk.z.back();
    out.warnings.push_back("robust segmentation: no collared leaf found; the stem top is the traced column top");
  }
  out.stem_top_z = top_collar;

  SegmentedLeaf whorl;
  whorl.whorl = true;
  whorl.base_base = axis->pointAtHeight(top_collar);
  constexpr double kWhorlAboveCollarM = 0.004;  // the sheath reaches a little above the collar
  for (std::size_t i : column) {
    (pts[i].z() > top_collar + kWhorlAboveCollarM ? whorl.points : out.stem_points).push_back(i);
  }
  constexpr double kCollarToleranceM = 0.01;
  constexpr double kAboveCollarM = 0.015;
  // The trunk followed the first axis; against the final one, leaf points hugging the stem
  // below the top collar are stem.
  const double stem_reach = axis->radius_m + p.trunk.margin_m;
  for (Candidate& c : cands) {
    Indices keep;
    for (std::size_t i : c.points) {
      const bool stem = pts[i].z() <= top_collar && axis->distance(pts[i].cast<double>()) <= stem_reach;
      (stem ? out.stem_points : keep).push_back(i);
    }
    c.points.swap(keep);
  }
  const auto addLeaf = [&](Candidate& c) {
    SegmentedLeaf leaf;
    leaf.points = std::move(c.points);
    leaf.base_base = c.base;
    leaf.midrib_base = std::move(c.midrib.polyline_base);
    out.leaves.push_back(std::move(leaf));
  };
  std::vector<Candidate*> unfolded_above_collar;  // into cands, which no longer changes
  for (Candidate& c : cands) {
    if (c.points.empty()) continue;
    // A steep cluster from at or above the top collar is the whorl leaning out of the trunk;
    // below it, a steeply rising collared leaf. No collared leaf grows above the top collar:
    // anything attached higher is the whorl.
    const bool above = c.base.z() > top_collar + kAboveCollarM && c.nearest <= trunk.radius + p.max_attach_gap_m;
    const bool whorl_like = (c.steep && c.base.z() >= top_collar - kCollarToleranceM) || above;
    // ... unless it already bends away from the stem as a blade of its own: unfolded (a
    // young blade still rises to its tip; smaller pieces are fragments, not leaves).
    const double unfolded_reach = std::max(p.min_unfolded_reach_m, p.min_unfolded_reach_radii * axis->radius_m);
    const bool unfolded = c.points.size() >= p.fragment_max_points && c.chord_elevation > 0 &&
                          c.chord_elevation <= p.unfolded_max_elevation_rad && c.reach - trunk.radius >= unfolded_reach;
    if (whorl_like && !unfolded) {
      whorl.points.insert(whorl.points.end(), c.points.begin(), c.points.end());
    } else if (whorl_like) {
      unfolded_above_collar.push_back(&c);
    } else {
      addLeaf(c);
    }
  }
  // A young plant's whorl is a tube a few millimetres across, seen mostly through mixed
  // pixels: they count towards finding it (not towards its shape).
  std::size_t mixed_seen = 0;
  for (std::size_t i : mixed) mixed_seen += pts[i].z() > top_collar + kWhorlAboveCollarM && trunk.contains(pts[i], p.trunk.slice_m);
  const auto whorlFound = [&] {
    return whorl.points.size() >= p.min_whorl_trusted_points && whorl.points.size() + mixed_seen >= p.min_leaf_points;
  };
  // An unfolded leaf leaves the whorl below the whorl's top, where the inner leaves rise on;
  // a blade leaving at its very top is the whorl's own tip bending away.
  float whorl_top = -1e9f;
  for (std::size_t i : whorl.points) whorl_top = std::max(whorl_top, pts[i].z());
  const bool tip_rule = p.unfolded_max_base_share < 1 && whorlFound() && whorl_top > top_collar;
  const double tip_from = top_collar + p.unfolded_max_base_share * (whorl_top - top_collar);
  for (Candidate* c : unfolded_above_collar) {
    if (tip_rule && c->base.z() > tip_from) {
      whorl.points.insert(whorl.points.end(), c->points.begin(), c->points.end());
    } else {
      addLeaf(*c);
    }
  }
  if (!whorlFound()) return;
  if (SegmentedLeaf* owner = leafWhoseLowerPartIsTheWhorl(pts, whorl, p, out.leaves)) {
    // Its base and midrib stay as traced: the sliver lies above the base, beside the midrib's
    // first part, so they describe the whole leaf.
    owner->points.insert(owner->points.end(), whorl.points.begin(), whorl.points.end());
    return;
  }
  if (p.split_whorl) {
    for (SegmentedLeaf& leaf : splitWhorl(pts, whorl, top_collar, p)) out.leaves.push_back(std::move(leaf));
  } else {
    out.leaves.push_back(std::move(whorl));
  }
}

/// The segmentation at the lengths of `params` as they are.
StemLeafSegmentation segmentAtDesignScale(const MergedCloud& cloud, double soil_height_m,
                                          const SegmentationParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  StemLeafSegmentation out;
  out.soil_height_m = soil_height_m;
  const std::vector<Eigen::Vector3f>& pts = cloud.points_base;
  const bool has_conf = cloud.confidence.size() == pts.size();
  std::vector<char> is_trusted(pts.size(), 0);
  Indices trusted, mixed;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite() || pts[i].z() < soil_height_m + params.soil_margin_m) continue;
    if (has_conf && cloud.confidence[i] < params.min_confidence) {
      mixed.push_back(i);
      continue;
    }
    is_trusted[i] = 1;
    trusted.push_back(i);
  }
  out.trusted_points = trusted.size();
  if (trusted.size() < params.min_leaf_points) {
    out.warnings.push_back("segmentation: only " + std::to_string(trusted.size()) +
                           " trusted plant points above the soil; nothing to segment");
  } else if (params.method == SegmentationMethod::Thesis) {
    segmentThesis(pts, trusted, params, out);
  } else {
    segmentRobust(pts, trusted, mixed, params, out);
  }
  if (out.leaves.empty() && trusted.size() >= params.min_leaf_points) out.warnings.push_back("segmentation: no leaf found");
  orderLeaves(out);
  finishLabels(pts, is_trusted, out);
  out.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// Height above the soil under which 99 % of the plant's points lie (a stray point does not
/// make a seedling tall); 0 without points above the soil.
double plantHeight(const std::vector<Eigen::Vector3f>& pts, double soil_height_m, double soil_margin_m) {
  std::vector<float> z;
  for (const Eigen::Vector3f& p : pts) {
    if (p.allFinite() && p.z() >= soil_height_m + soil_margin_m) z.push_back(p.z());
  }
  if (z.empty()) return 0;
  const auto at = z.begin() + static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(z.size() - 1));
  std::nth_element(z.begin(), at, z.end());
  return *at - soil_height_m;
}

}  // namespace

StemLeafSegmentation segmentStemLeaves(const MergedCloud& cloud, double soil_height_m,
                                       const SegmentationParams& params) {
  const double height = plantHeight(cloud.points_base, soil_height_m, params.soil_margin_m);
  if (params.design_plant_height_m <= 0 || height <= params.design_plant_height_m) {
    return segmentAtDesignScale(cloud, soil_height_m, params);
  }
  // Shrink about the soil below the origin, segment, and grow what was found back. The
  // sensor's noise and edge widening are what they are at any plant size.
  const double k = height / params.design_plant_height_m;
  SegmentationParams shrunk_params = params;
  shrunk_params.soil_margin_m /= k;
  shrunk_params.trunk.width_bias_m /= k;
  const Eigen::Vector3d origin(0, 0, soil_height_m);
  MergedCloud shrunk = cloud;
  for (Eigen::Vector3f& p : shrunk.points_base) p = (origin + (p.cast<double>() - origin) / k).cast<float>();
  StemLeafSegmentation out = segmentAtDesignScale(shrunk, soil_height_m, shrunk_params);
  const auto grow = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(origin + (p - origin) * k); };
  if (out.stem) {
    out.stem->point_base = grow(out.stem->point_base);
    out.stem->radius_m *= k;
  }
  if (out.stem_top_z) out.stem_top_z = soil_height_m + (*out.stem_top_z - soil_height_m) * k;
  for (SegmentedLeaf& leaf : out.leaves) {
    leaf.base_base = grow(leaf.base_base);
    for (Eigen::Vector3d& q : leaf.midrib_base) q = grow(q);
  }
  out.length_scale = k;
  char note[160];
  std::snprintf(note, sizeof note,
                "segmentation: the plant is %.2f m tall, over the %.2f m its lengths are set for; it was "
                "segmented shrunk %.2f times",
                height, params.design_plant_height_m, k);
  out.warnings.push_back(note);
  return out;
}

StemLeafSegmentation segmentStemLeaves(const std::vector<Eigen::Vector3f>& points_base, double soil_height_m,
                                       const SegmentationParams& params) {
  MergedCloud cloud;
  cloud.points_base = points_base;
  return segmentStemLeaves(cloud, soil_height_m, params);
}

}  // namespace phenoarm::core
