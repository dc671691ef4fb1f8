// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The true leaf centre and its axes, and errors measured in them, for the benchmarks that aim
// at leaf centres (bench-probing, bench-targeting): one definition, so their figures compare.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/truth.h"
#include "core/types.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/acquisition/station_config.h"
#include "devices/sim/maize_plant.h"
#include "devices/sim/session_simulator.h"

namespace phenoarm::bench {

/// The plant simulatePlant(params, seed, ...) recorded, generated again for its mesh (as
/// simulateSession generates it: the seed's stage, standing at the station's plant base).
inline devices::sim::MaizePlant regeneratePlant(const devices::sim::SimulatedSessionParams& params,
                                                std::uint64_t seed,
                                                const devices::StationConfig& station) {
  devices::sim::MaizePlantParams pp = params.plant;
  pp.stage = devices::sim::growthStageForSeed(seed);
  pp.stem_base_base = station.plant_base_base;
  return devices::sim::generateMaizePlant(pp, seed);
}

/// The true leaf axes at its centre: midrib tangent, surface normal (upper side), across.
struct TrueLeafAxes {
  Eigen::Vector3d centre, along, normal, across;
};

/// The midrib tangent from the polyline segment holding the arc-length midpoint, the normal
/// from the leaf's mesh triangles within 10 mm of the centre (area-weighted, each turned to
/// agree with the nearest one, then upwards as leafTargetFrame turns the measured one).
inline std::optional<TrueLeafAxes> trueAxes(const core::LeafTruth& leaf,
                                            const devices::sim::Mesh& mesh) {
  const auto& m = leaf.midrib_base;
  if (m.size() < 2) return std::nullopt;
  TrueLeafAxes a;
  a.centre = devices::polylineMidpoint(m);
  double total = 0;
  for (std::size_t i = 1; i < m.size(); ++i) total += (m[i] - m[i - 1]).norm();
  double remaining = total / 2;
  a.along = (m[1] - m[0]).normalized();
  for (std::size_t i = 1; i < m.size(); ++i) {
    const double seg = (m[i] - m[i - 1]).norm();
    if (seg > 0 && remaining <= seg) {
      a.along = (m[i] - m[i - 1]) / seg;
      break;
    }
    remaining -= seg;
  }
  const std::uint32_t label = core::leafLabel(leaf.index);
  Eigen::Vector3d ref = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
  double nearest = 1e9;
  std::vector<Eigen::Vector3d> normals;  // area-weighted
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.labels[t] != label) continue;
    const Eigen::Vector3d p0 = mesh.vertices[mesh.triangles[t][0]].cast<double>();
    const Eigen::Vector3d p1 = mesh.vertices[mesh.triangles[t][1]].cast<double>();
    const Eigen::Vector3d p2 = mesh.vertices[mesh.triangles[t][2]].cast<double>();
    const double d = ((p0 + p1 + p2) / 3 - a.centre).norm();
    if (d > 0.010) continue;
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0) / 2;
    normals.push_back(n);
    if (d < nearest) nearest = d, ref = n;
  }
  for (const Eigen::Vector3d& n : normals) sum += n.dot(ref) >= 0 ? n : Eigen::Vector3d(-n);
  if (sum.norm() < 1e-12) return std::nullopt;
  a.normal = (sum - sum.dot(a.along) * a.along).normalized();
  if (a.normal.z() < 0) a.normal = -a.normal;
  a.across = a.normal.cross(a.along);
  return a;
}

/// Value at quantile q (nearest rank) of v; 0 when empty.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

/// |error| components in the true leaf axes, mm.
struct Components {
  std::vector<double> across, along, normal, total;
  void add(const Eigen::Vector3d& e, const TrueLeafAxes& a) {
    across.push_back(std::fabs(e.dot(a.across)) * 1e3);
    along.push_back(std::fabs(e.dot(a.along)) * 1e3);
    normal.push_back(std::fabs(e.dot(a.normal)) * 1e3);
    total.push_back(e.norm() * 1e3);
  }
};

/// Median, mean and p90 of each component, with the thesis's probing figures beside them.
inline void printTable(const char* title, const Components& c) {
  std::printf("%s (%zu leaves)\n", title, c.total.size());
  std::printf("  %-22s %8s %8s %8s   thesis\n", "component", "median", "mean", "p90");
  const auto row = [](const char* name, const std::vector<double>& v, const char* thesis) {
    std::printf("  %-22s %8.2f %8.2f %8.2f   %s\n", name, quantile(v, 0.5), mean(v),
                quantile(v, 0.9), thesis);
  };
  row("across the midrib, mm", c.across, "12 mm");
  row("along the midrib, mm", c.along, "23 mm");
  row("along the normal, mm", c.normal, "-");
  row("3D distance, mm", c.total, "-");
}

}  // namespace phenoarm::bench
