// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Simulated sessions with per-point truth, shared by the filtering tests
// (test_workspace_crop, test_outlier_removal, test_view_registration).

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/pcd_io.h"
#include "core/session.h"
#include "core/view_merge.h"
#include "devices/sim/maize_plant.h"
#include "devices/sim/scene.h"
#include "devices/sim/session_simulator.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core::testing {

using phenoarm::testing::TempDir;

/// A simulated session loaded back, with its truth label images and the plant's mesh.
struct SimCase {
  LoadedSession session;
  std::vector<LabelImage> labels;  ///< per view
  devices::sim::MaizePlant plant;  ///< regenerated with the simulator's params and seed
  double soil_height_m = 0;
};

inline devices::sim::SimulatedSessionParams simParams(devices::sim::GrowthStage stage) {
  devices::sim::SimulatedSessionParams params;
  params.plant.stage = stage;
  return params;
}

/// Simulates, writes and reads back one session under `dir`; aborts the test on failure.
inline SimCase simulateCase(const devices::sim::SimulatedSessionParams& params, std::uint64_t seed,
                            const std::filesystem::path& dir) {
  NullProgress progress;
  auto written = devices::sim::simulateSession(params, seed, dir, "2026-12-14T10:00:00Z", progress);
  if (!written) throw std::runtime_error(written.error().message);
  auto loaded = loadSession(*written);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  SimCase c;
  c.session = std::move(loaded.value());
  for (std::size_t v = 0; v < c.session.views.size(); ++v) {
    const std::string index = (v < 10 ? "0" : "") + std::to_string(v);
    auto labels = readLabelPcd(*written / ("truth/view_" + index + "_labels.pcd"));
    if (!labels) throw std::runtime_error(labels.error().message);
    c.labels.push_back(std::move(labels.value()));
  }
  c.soil_height_m = devices::sim::soilSurfaceHeight(params.scene);
  // The simulator stands the plant on the soil at the pot centre; same params, same plant.
  devices::sim::MaizePlantParams plant = params.plant;
  plant.stem_base_base = Eigen::Vector3d(params.scene.pot_center_xy.x(),
                                         params.scene.pot_center_xy.y(), c.soil_height_m);
  c.plant = devices::sim::generateMaizePlant(plant, seed);
  return c;
}

/// Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
inline float pointTriangleDistance(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                   const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const float denom = 1.0f / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

/// A plant-labelled point farther than this from the plant's surface is a mixed pixel: the
/// label image names the brightest surface in the pixel, not where the point landed. 15 mm
/// is about 4 sigma of the range noise of a leaf at 0.8 m (3.6 mm with weak returns).
constexpr float kPlantSurfaceToleranceM = 0.015f;

/// What each point of a merged cloud truly is.
enum class PointTruth : std::uint8_t { Background, PlantSurface, PlantMixed };

/// Truth of every point of `cloud` (needs view_index and pixel_index).
inline std::vector<PointTruth> classifyPoints(const MergedCloud& cloud, const SimCase& c) {
  const auto& mesh = c.plant.mesh;
  std::vector<Eigen::AlignedBox3f> boxes;
  boxes.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    Eigen::AlignedBox3f box(mesh.vertices[t[0]]);
    box.extend(mesh.vertices[t[1]]).extend(mesh.vertices[t[2]]);
    boxes.push_back(box);
  }
  std::vector<PointTruth> truth(cloud.points_base.size(), PointTruth::Background);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::uint32_t label = c.labels[cloud.view_index[i]].labels[cloud.pixel_index[i]];
    if (label == kLabelBackground) continue;
    const Eigen::Vector3f& p = cloud.points_base[i];
    bool near = false;
    for (std::size_t t = 0; t < boxes.size() && !near; ++t) {
      if (boxes[t].exteriorDistance(p) > kPlantSurfaceToleranceM) continue;
      const auto& tri = mesh.triangles[t];
      near = pointTriangleDistance(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                   mesh.vertices[tri[2]]) <= kPlantSurfaceToleranceM;
    }
    truth[i] = near ? PointTruth::PlantSurface : PointTruth::PlantMixed;
  }
  return truth;
}

/// Counts of each kind of point.
struct TruthCounts {
  std::size_t background = 0, plant_surface = 0, plant_mixed = 0;
};

inline TruthCounts countTruth(const std::vector<PointTruth>& truth) {
  TruthCounts n;
  for (PointTruth t : truth) {
    if (t == PointTruth::Background) ++n.background;
    if (t == PointTruth::PlantSurface) ++n.plant_surface;
    if (t == PointTruth::PlantMixed) ++n.plant_mixed;
  }
  return n;
}

/// The views of `session` with each one replaced by `filter(view)`.
template <class Filter>
LoadedSession filterViews(const LoadedSession& session, Filter filter) {
  LoadedSession out = session;
  for (auto& view : out.views) view = filter(view);
  return out;
}

}  // namespace phenoarm::core::testing
