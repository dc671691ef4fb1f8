// SPDX-License-Identifier: GPL-3.0-or-later
// Stem/leaf segmentation on real maize plants (seg4maize test samples), on their dense points.
//
// usage: bench-seg4maize [--data DIR] [--spacing-tolerance F] [--verbose 1] [--tof 1]
// DIR defaults to ../shared/data/seg4maize beside the checkout. Each plant is loaded and
// normalised (core/seg4maize_plant.h: metres, +z up, stem base at the origin, soil z = 0),
// segmented with both methods at their defaults, and scored against its organ partition
// (core/organ_segmentation_score.h). Prints one line per plant and the totals: overall, for
// the two groups of the data set (plants 1-30 in mm, 0.13 to 1.75 m tall; 31-40 in cm,
// seedlings of 9-23 cm) and for the plants up to 0.5 m, the size the station frames.
// With F > 0 (a sensitivity run, not the defaults) the clustering linkage distance becomes
// max(default, F * median nearest-neighbour spacing of the plant): the larger plants are
// thinned to 5-9 mm spacing, near the 8 mm default chosen for the ToF camera's spacing.
// --verbose 1 prints, per truth organ, where its points went (the two largest shares).
// --tof 1 adds the same after a virtual time-of-flight scan: each plant, its points turned
// into small discs (devices/sim/point_splat_mesh.h), stands in the simulated station on the
// soil at the pot axis and is scanned from the default views (ViewArc) by the simulated SR4000;
// the whole pipeline (runPipeline) then processes the views. A scanned point's truth is the
// organ of the nearest dense point within 1 cm (4 sigma of the range noise at 0.7 m;
// farther points are noise and not scored). Leaf counts are compared with all organs and
// with the visible ones (at least 20 scanned points).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/freed_memory_reuse.h"
#include "core/organ_segmentation_score.h"
#include "core/pipeline.h"
#include "core/point_grid.h"
#include "core/seg4maize_plant.h"
#include "core/stem_leaf_segmentation.h"
#include "devices/sim/mesh_scan.h"
#include "devices/sim/point_splat_mesh.h"
#include "devices/sim/scene.h"

namespace {

using namespace phenoarm;
namespace fs = std::filesystem;

struct Tally {
  int plants = 0, exact = 0, truth_leaves = 0, recovered = 0, over = 0, under = 0, no_stem = 0;
  double stem_leaf = 0, organ = 0, unlabelled = 0, stem_recall = 0, stem_precision = 0, ms = 0;
  void add(const core::OrganSegmentationScore& s, bool stem_found, double elapsed_ms) {
    ++plants;
    exact += s.leaf_count_exact;
    over += s.predicted_leaves > s.truth_leaves;
    under += s.predicted_leaves < s.truth_leaves;
    truth_leaves += s.truth_leaves;
    recovered += s.leaves_recovered;
    stem_leaf += s.stem_leaf_accuracy;
    organ += s.organ_accuracy;
    unlabelled += s.unlabelled_fraction;
    stem_recall += s.stem_recall;
    stem_precision += s.stem_precision;
    no_stem += !stem_found;
    ms += elapsed_ms;
  }
  void print(const char* name) const {
    if (!plants) return;
    const double n = plants;
    std::printf(
        "  %-22s plants %2d  leaf count exact %5.1f %% (over %d, under %d)  stem/leaf acc %5.1f %% "
        " ",
        name, plants, 100.0 * exact / n, over, under, 100.0 * stem_leaf / n);
    std::printf("organ acc %5.1f %%  leaves recovered (IoU>=0.5) %5.1f %%  unlabelled %4.1f %%  ",
                100.0 * organ / n, truth_leaves ? 100.0 * recovered / truth_leaves : 0.0,
                100.0 * unlabelled / n);
    std::printf("stem recall %5.1f %% precision %5.1f %%  no stem %d  mean %.1f ms\n",
                100.0 * stem_recall / n, 100.0 * stem_precision / n, no_stem, ms / n);
  }
};

/// The simulated station's views frame the plant up to about 0.5 m above the soil
/// (devices/sim/session_simulator.h): the size range the pipeline was designed for.
constexpr double kFramedHeightM = 0.5;

/// Median distance from a point to its nearest neighbour (metres).
double medianSpacing(const std::vector<Eigen::Vector3f>& pts) {
  std::vector<float> nn(pts.size(), std::numeric_limits<float>::max());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      const float d = (pts[i] - pts[j]).squaredNorm();
      nn[i] = std::min(nn[i], d);
      nn[j] = std::min(nn[j], d);
    }
  }
  if (nn.empty()) return 0;
  std::nth_element(nn.begin(), nn.begin() + static_cast<std::ptrdiff_t>(nn.size() / 2), nn.end());
  return std::sqrt(static_cast<double>(nn[nn.size() / 2]));
}

std::string labelName(std::uint32_t l) {
  if (l == core::kLabelStem) return "stem";
  if (core::isLeafLabel(l)) return "leaf" + std::to_string(l - core::kLabelLeafBase);
  return "none";
}

/// Per truth organ: its size, height range and the two predicted labels that took most of it.
void printConfusion(const char* method, const core::Seg4MaizePlant& plant,
                    const std::vector<std::uint32_t>& pred) {
  std::printf("    %s:", method);
  std::map<std::uint32_t, std::map<std::uint32_t, int>> share;
  for (std::size_t i = 0; i < pred.size(); ++i) share[plant.truth_labels[i]][pred[i]] += 1;
  for (const auto& [t, row] : share) {
    std::vector<std::pair<int, std::uint32_t>> v;
    int n = 0;
    for (const auto& [p, c] : row) {
      v.emplace_back(c, p);
      n += c;
    }
    std::sort(v.rbegin(), v.rend());
    std::printf("  %s(%d)->%s %.0f%%", labelName(t).c_str(), n, labelName(v[0].second).c_str(),
                100.0 * v[0].first / n);
    if (v.size() > 1)
      std::printf(",%s %.0f%%", labelName(v[1].second).c_str(), 100.0 * v[1].first / n);
  }
  std::printf("\n");
}

/// Labels of `scanned` points by the nearest point of the plant (`dense`, same frame) within
/// max_m; kLabelBackground beyond.
std::vector<std::uint32_t> nearestTruth(const std::vector<Eigen::Vector3f>& dense,
                                        const std::vector<std::uint32_t>& labels,
                                        const core::LabelledCloud& scanned, float max_m) {
  const core::PointGrid grid(dense, max_m);
  std::vector<std::uint32_t> out(scanned.size(), core::kLabelBackground);
  for (std::size_t i = 0; i < scanned.size(); ++i) {
    float d2 = 0;
    const int j =
        grid.nearest(Eigen::Vector3f(scanned[i].x, scanned[i].y, scanned[i].z), max_m, d2);
    if (j >= 0) out[i] = labels[static_cast<std::size_t>(j)];
  }
  return out;
}

/// The --tof run (see the file comment).
void runTof(const std::vector<fs::path>& folders,
            const std::vector<std::pair<const char*, core::SegmentationMethod>>& methods) {
  const devices::sim::SimulatedSessionParams sim;
  std::printf(
      "\nafter a virtual time-of-flight scan (%zu views at %.2f m, %.0f deg elevation, simulated "
      "SR4000, whole "
      "pipeline)\n",
      sim.views.azimuths_deg.size(), sim.views.distance_m, sim.views.elevation_deg);
  std::printf(
      "columns per method: predicted leaves, = exact vs all organs (v: exact vs visible ones), "
      "stem/leaf %%, organ %%\n");
  std::printf("%-9s %6s %6s %7s | %-22s | %-22s\n", "plant", "H_m", "points", "vis/lvs", "thesis",
              "robust");
  const Eigen::Vector3f at(static_cast<float>(sim.scene.pot_center_xy.x()),
                           static_cast<float>(sim.scene.pot_center_xy.y()),
                           static_cast<float>(devices::sim::soilSurfaceHeight(sim.scene)));
  std::vector<Tally> all(methods.size()), framed(methods.size());
  std::vector<int> exact_visible(methods.size(), 0), exact_visible_framed(methods.size(), 0);
  core::NullProgress quiet;
  for (std::size_t n = 0; n < folders.size(); ++n) {
    auto plant = core::loadSeg4MaizePlant(folders[n]);
    if (!plant) continue;
    std::vector<Eigen::Vector3f> placed = plant->points;
    for (Eigen::Vector3f& p : placed) p += at;
    const devices::sim::Mesh mesh = devices::sim::splatPoints(placed, plant->truth_labels);
    const devices::sim::MeshScan scan =
        devices::sim::scanMeshInStation(mesh, sim, 1000 + n, plant->name);
    std::printf("%-9s %6.3f", plant->name.c_str(), plant->height_m);
    bool first = true;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      core::PipelineParams params;
      params.segmentation.method = methods[m].second;
      const auto t0 = std::chrono::steady_clock::now();
      auto out = core::runPipeline(scan.session, params, quiet);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (!out) continue;
      const std::vector<std::uint32_t> truth =
          nearestTruth(placed, plant->truth_labels, out->segmented, 0.01f);
      std::vector<std::uint32_t> pred;
      std::map<std::uint32_t, int> per_organ;
      for (std::size_t i = 0; i < truth.size(); ++i) {
        pred.push_back(out->segmented[i].label);
        per_organ[truth[i]] += 1;
      }
      int visible = 0;
      for (const auto& [label, count] : per_organ)
        visible += core::isLeafLabel(label) && count >= 20;
      core::OrganSegmentationScore s = core::scoreOrganSegmentation(truth, pred);
      // Against all organs, not just those the scan saw.
      s.truth_leaves = plant->leaf_count;
      s.leaf_count_exact = s.predicted_leaves == plant->leaf_count;
      if (first) {
        std::printf(" %6zu %3d/%-3d", truth.size(), visible, plant->leaf_count);
        first = false;
      }
      const bool ev = s.predicted_leaves == visible;
      std::printf(" | %3d%s%s %5.1f %5.1f      ", s.predicted_leaves,
                  s.leaf_count_exact ? "=" : "x", ev ? "v" : " ", 100 * s.stem_leaf_accuracy,
                  100 * s.organ_accuracy);
      const bool stem_found = out->traits.traits.stem_height_m.has_value();
      all[m].add(s, stem_found, ms);
      exact_visible[m] += ev;
      if (plant->height_m <= kFramedHeightM) {
        framed[m].add(s, stem_found, ms);
        exact_visible_framed[m] += ev;
      }
    }
    std::printf("\n");
  }
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::printf("\nmethod %s, after the scan (mean ms is the whole pipeline):\n", methods[m].first);
    all[m].print("all plants");
    std::printf("  %-22s leaf count exact against the visible leaves: %.1f %%\n", "",
                all[m].plants ? 100.0 * exact_visible[m] / all[m].plants : 0.0);
    framed[m].print("plants up to 0.5 m");
    std::printf("  %-22s leaf count exact against the visible leaves: %.1f %%\n", "",
                framed[m].plants ? 100.0 * exact_visible_framed[m] / framed[m].plants : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  phenoarm::core::keepFreedMemoryForReuse();  // as phenoarm and phenoarm-cli do
  fs::path data = fs::path(PHENOARM_SHARED_DIR) / "data" / "seg4maize";
  double spacing_tolerance = 0;
  bool verbose = false;
  bool tof = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--data")) data = argv[i + 1];
    if (!std::strcmp(argv[i], "--spacing-tolerance")) spacing_tolerance = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--verbose")) verbose = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--tof")) tof = std::atoi(argv[i + 1]) != 0;
  }
  const std::vector<fs::path> folders = core::listSeg4MaizePlants(data);
  if (folders.empty()) {
    std::fprintf(stderr,
                 "no plant_N folders under %s; pass --data DIR (the seg4maize test samples)\n",
                 data.string().c_str());
    return 1;
  }
  const std::vector<std::pair<const char*, core::SegmentationMethod>> methods = {
      {"thesis", core::SegmentationMethod::Thesis}, {"robust", core::SegmentationMethod::Robust}};
  std::printf("stem/leaf segmentation on the dense points of %zu real maize plants (%s)\n",
              folders.size(), data.string().c_str());
  std::printf(
      "columns per method: predicted leaves, stem/leaf point accuracy %%, organ accuracy %%, "
      "leaves recovered\n");
  if (spacing_tolerance > 0) {
    std::printf("sensitivity run: cluster tolerance max(default, %.2f x median point spacing)\n",
                spacing_tolerance);
  }
  std::printf("%-9s %4s %6s %6s %5s %4s | %-25s | %-25s\n", "plant", "unit", "H_m", "stem_mm",
              "sp_mm", "lvs", "thesis", "robust");

  std::vector<Tally> all(methods.size()), large(methods.size()), small(methods.size()),
      framed(methods.size());
  for (const fs::path& folder : folders) {
    auto plant = core::loadSeg4MaizePlant(folder);
    if (!plant) {
      std::fprintf(stderr, "%s: %s\n", folder.string().c_str(), plant.error().message.c_str());
      return 1;
    }
    const bool seedling = plant->unit == "cm";
    std::vector<std::vector<std::uint32_t>> labels(methods.size());
    const double spacing = medianSpacing(plant->points);
    std::printf("%-9s %4s %6.3f %6.1f %5.1f %4d", plant->name.c_str(), plant->unit.c_str(),
                plant->height_m, plant->stem_diameter_m * 1e3, spacing * 1e3, plant->leaf_count);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      core::SegmentationParams params;
      params.method = methods[m].second;
      if (spacing_tolerance > 0) {
        params.cluster_tolerance_m =
            std::max(params.cluster_tolerance_m, spacing_tolerance * spacing);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const core::StemLeafSegmentation seg = core::segmentStemLeaves(plant->points, 0.0, params);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const core::OrganSegmentationScore s =
          core::scoreOrganSegmentation(plant->truth_labels, seg.labels);
      labels[m] = seg.labels;
      std::printf(" | %3d%s %5.1f %5.1f %2d/%-2d%s", s.predicted_leaves,
                  s.leaf_count_exact ? "=" : "x", 100 * s.stem_leaf_accuracy,
                  100 * s.organ_accuracy, s.leaves_recovered, s.truth_leaves,
                  seg.stem ? "     " : " nost");
      all[m].add(s, seg.stem.has_value(), ms);
      (seedling ? small : large)[m].add(s, seg.stem.has_value(), ms);
      if (plant->height_m <= kFramedHeightM) framed[m].add(s, seg.stem.has_value(), ms);
    }
    std::printf("\n");
    if (verbose) {
      for (std::size_t m = 0; m < methods.size(); ++m)
        printConfusion(methods[m].first, *plant, labels[m]);
    }
  }
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::printf("\nmethod %s:\n", methods[m].first);
    all[m].print("all plants");
    large[m].print("plants in mm (1-30)");
    small[m].print("plants in cm (31-40)");
    framed[m].print("plants up to 0.5 m");
  }
  if (tof) runTof(folders, methods);
  std::printf("\ntarget (issue 3): leaf count exact for at least 80 %% of the real plants\n");
  return 0;
}
