// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geodesic_branches.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "core/geodesic_distance.h"

namespace phenoarm::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

struct Node {
  int level = 0;
  int parent = -1;
  std::vector<int> children;
  int height = 0;  ///< levels below the deepest descendant
  bool rejoins = false;  ///< its tip touches a higher level of another branch
};

}  // namespace

std::vector<std::vector<std::size_t>> splitGeodesicBranches(const std::vector<Eigen::Vector3f>& pts,
                                                            const std::vector<double>& root_distance,
                                                            const GeodesicBranchParams& p) {
  const std::size_t n = pts.size();
  std::vector<std::vector<std::size_t>> parts;
  if (n == 0) return parts;
  const double rmin = *std::min_element(root_distance.begin(), root_distance.end());
  std::vector<double> seed(n, kInf);
  for (std::size_t i = 0; i < n; ++i) {
    if (root_distance[i] <= rmin + p.root_band_m) seed[i] = 0;
  }
  const RadiusGraph graph(pts, p.neighbour_radius_m);
  const std::vector<double> g = graph.distances(std::move(seed));
  std::vector<int> level(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (g[i] < kInf) level[i] = static_cast<int>(g[i] / p.level_m);
  }

  // Level-set components (union-find over same-level edges) become the skeleton nodes.
  std::vector<std::vector<int>> nbs(n);
  std::vector<int> uf(n);
  std::iota(uf.begin(), uf.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (level[i] < 0) continue;
    nbs[i].assign(graph.neighboursBegin(i), graph.neighboursEnd(i));
    for (int j : nbs[i]) {
      if (level[static_cast<std::size_t>(j)] == level[i]) uf[static_cast<std::size_t>(findRoot(uf, j))] = findRoot(uf, static_cast<int>(i));
    }
  }
  std::map<int, int> node_of_root;
  std::vector<int> node(n, -1);
  std::vector<Node> nodes;
  for (std::size_t i = 0; i < n; ++i) {
    if (level[i] < 0) continue;
    const int r = findRoot(uf, static_cast<int>(i));
    auto it = node_of_root.find(r);
    if (it == node_of_root.end()) {
      it = node_of_root.emplace(r, static_cast<int>(nodes.size())).first;
      Node nd;
      nd.level = level[i];
      nodes.push_back(nd);
    }
    node[i] = it->second;
  }
  // Parent: the node one level down touched by the most edges.
  std::vector<std::map<int, int>> votes(nodes.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (node[i] < 0) continue;
    for (int j : nbs[i]) {
      const int nj = node[static_cast<std::size_t>(j)];
      if (nj >= 0 && nodes[static_cast<std::size_t>(nj)].level == level[i] - 1) ++votes[static_cast<std::size_t>(node[i])][nj];
    }
  }
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    int best = -1, best_v = 0;
    for (const auto& [nj, v] : votes[k]) {
      if (v > best_v) {
        best_v = v;
        best = nj;
      }
    }
    nodes[k].parent = best;
    if (best >= 0) nodes[static_cast<std::size_t>(best)].children.push_back(static_cast<int>(k));
  }
  // A node rejoins when one of its points touches a node one level up that is not its child.
  for (std::size_t i = 0; i < n; ++i) {
    if (node[i] < 0) continue;
    const int ni = node[i];
    for (int j : nbs[i]) {
      const int nj = node[static_cast<std::size_t>(j)];
      if (nj >= 0 && nodes[static_cast<std::size_t>(nj)].level == level[i] + 1 &&
          nodes[static_cast<std::size_t>(nj)].parent != ni) {
        nodes[static_cast<std::size_t>(ni)].rejoins = true;
      }
    }
  }
  // Heights, deepest levels first.
  std::vector<int> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return nodes[static_cast<std::size_t>(a)].level > nodes[static_cast<std::size_t>(b)].level;
  });
  for (int k : order) {
    Node& nd = nodes[static_cast<std::size_t>(k)];
    for (int c : nd.children) nd.height = std::max(nd.height, nodes[static_cast<std::size_t>(c)].height + 1);
  }
  // Whether a subtree ends free: its deepest path's tip does not rejoin another branch.
  std::vector<int> part_of(nodes.size(), -1);
  std::vector<std::size_t> part_points;
  std::vector<std::size_t> counts(nodes.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (node[i] >= 0) ++counts[static_cast<std::size_t>(node[i])];
  }
  const auto subtreeSize = [&](int root) {
    std::size_t count = 0;
    std::vector<int> st{root};
    while (!st.empty()) {
      const int k = st.back();
      st.pop_back();
      count += counts[static_cast<std::size_t>(k)];
      for (int c : nodes[static_cast<std::size_t>(k)].children) st.push_back(c);
    }
    return count;
  };
  const auto endsFree = [&](int k) {
    while (true) {
      const Node& nd = nodes[static_cast<std::size_t>(k)];
      if (nd.children.empty()) return !nd.rejoins;
      int deepest = nd.children.front();
      for (int c : nd.children) {
        if (nodes[static_cast<std::size_t>(c)].height > nodes[static_cast<std::size_t>(deepest)].height) deepest = c;
      }
      k = deepest;
    }
  };
  // Decompose: a part follows its deepest child; qualifying side children start new parts.
  int parts_made = 0;
  std::vector<std::pair<int, int>> todo;  // (node, part)
  std::vector<int> roots;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (nodes[k].parent < 0) roots.push_back(static_cast<int>(k));
  }
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) {
    return nodes[static_cast<std::size_t>(a)].height > nodes[static_cast<std::size_t>(b)].height;
  });
  for (int r : roots) todo.emplace_back(r, parts_made++);
  while (!todo.empty()) {
    auto [k, part] = todo.back();
    todo.pop_back();
    part_of[static_cast<std::size_t>(k)] = part;
    const Node& nd = nodes[static_cast<std::size_t>(k)];
    int deepest = -1;
    for (int c : nd.children) {
      if (deepest < 0 || nodes[static_cast<std::size_t>(c)].height > nodes[static_cast<std::size_t>(deepest)].height) deepest = c;
    }
    for (int c : nd.children) {
      const Node& cn = nodes[static_cast<std::size_t>(c)];
      const bool side = c != deepest && (cn.height + 1) * p.level_m >= p.min_branch_m && endsFree(c) &&
                        subtreeSize(c) >= p.min_points;
      todo.emplace_back(c, side ? parts_made++ : part);
    }
  }
  parts.assign(static_cast<std::size_t>(parts_made), {});
  std::vector<int> point_part(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (node[i] >= 0) point_part[i] = part_of[static_cast<std::size_t>(node[i])];
  }
  // Unreached points join the part of their nearest reached point.
  for (std::size_t i = 0; i < n; ++i) {
    if (point_part[i] >= 0) continue;
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (node[j] >= 0 && (pts[j] - pts[i]).squaredNorm() < best) {
        best = (pts[j] - pts[i]).squaredNorm();
        point_part[i] = point_part[j];
      }
    }
    if (point_part[i] < 0) point_part[i] = 0;
  }
  // Parts too small or too short to be an organ (a stray root component) join the part of
  // their nearest point in another part.
  std::vector<double> gmin(parts.size(), kInf), gmax(parts.size(), 0);
  std::vector<std::size_t> size(parts.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = static_cast<std::size_t>(point_part[i]);
    ++size[q];
    if (g[i] < kInf) {
      gmin[q] = std::min(gmin[q], g[i]);
      gmax[q] = std::max(gmax[q], g[i]);
    }
  }
  for (std::size_t q = 1; q < parts.size(); ++q) {
    if (size[q] >= p.min_points && gmax[q] - std::min(gmin[q], gmax[q]) >= p.min_branch_m) continue;
    float best = std::numeric_limits<float>::infinity();
    int target = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (point_part[i] != static_cast<int>(q)) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (point_part[j] == static_cast<int>(q)) continue;
        const float d = (pts[j] - pts[i]).squaredNorm();
        if (d < best) {
          best = d;
          target = point_part[j];
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (point_part[i] == static_cast<int>(q)) point_part[i] = target;
    }
  }
  for (std::size_t i = 0; i < n; ++i) parts[static_cast<std::size_t>(point_part[i])].push_back(i);
  parts.erase(std::remove_if(parts.begin(), parts.end(), [](const auto& v) { return v.empty(); }), parts.end());
  return parts;
}

}  // namespace phenoarm::core
