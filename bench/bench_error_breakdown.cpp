// SPDX-License-Identifier: GPL-3.0-or-later
// Where the leaf-length error comes from: the skeleton measured on each leaf's own points
// (taken from the simulator's truth labels, so segmentation cannot err) next to the full
// pipeline, with signed errors, and the leaves the pipeline missed or split.
//
// usage: bench-error-breakdown [--plants N] [--seed S] [--verbose 1|2]
// --verbose 2 adds, per plant, what the views saw of each truth organ and which truth organs
// each measured organ's points came from (where a leaf was lost: unseen, or merged).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <numeric>
#include <tuple>
#include <string>
#include <unistd.h>
#include <vector>

#include "bench/simulated_plant.h"
#include "core/leaf_skeleton.h"
#include "core/pcd_io.h"
#include "core/pipeline.h"
#include "core/trait_evaluation.h"
#include "core/truth.h"
#include "devices/sim/session_simulator.h"

namespace {

using namespace phenoarm;
namespace fs = std::filesystem;

struct Options {
  int plants = 32;
  int seed = 1000;
  int verbose = 0;  ///< 1: per plant and leaf; 2: also each measured organ's truth make-up
  double elevation_deg = devices::sim::ViewArc{}.elevation_deg;
  double distance_m = devices::sim::ViewArc{}.distance_m;
  double look_at_m = devices::sim::ViewArc{}.look_at_height_m;
  core::PipelineParams pipeline;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--plants")) o.plants = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) o.seed = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--verbose")) o.verbose = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--elevation")) o.elevation_deg = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--distance")) o.distance_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--look-at")) o.look_at_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--tip-allowance")) o.pipeline.traits.skeleton.tip_allowance_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--whorl-tip-allowance")) o.pipeline.traits.whorl_tip_allowance_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--max-attach-gap")) o.pipeline.segmentation.max_attach_gap_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--min-collar-reach")) o.pipeline.segmentation.min_collar_reach_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--max-tip-extension"))
      o.pipeline.traits.skeleton.max_tip_extension_m = std::atof(argv[i + 1]);
  }
  return o;
}

/// Signed errors in percent: median, mean, and the median of the absolute values.
void printSigned(const char* title, std::vector<double> v) {
  if (v.empty()) {
    std::printf("  %-44s n 0\n", title);
    return;
  }
  std::vector<double> a;
  double sum = 0;
  for (double x : v) {
    a.push_back(std::abs(x));
    sum += x;
  }
  std::sort(v.begin(), v.end());
  std::sort(a.begin(), a.end());
  std::printf("  %-44s n %3zu  signed median %+6.1f mean %+6.1f  |abs| median %5.1f mean %5.1f p75 %5.1f %%\n", title,
              v.size(), v[v.size() / 2], sum / v.size(), a[a.size() / 2],
              std::accumulate(a.begin(), a.end(), 0.0) / a.size(), a[a.size() * 3 / 4]);
}

}  // namespace

/// Per truth organ, how many of its points the views saw, trusted and kept; per measured organ
/// of `segmented`, which truth organs its points came from (a point's truth is that of the
/// merged point at the same position: the pipeline moves no point).
void printComposition(const core::LabelledCloud& segmented, const core::MergedCloud& merged,
                      const std::vector<core::LabelImage>& labels) {
  std::map<std::tuple<float, float, float>, std::uint32_t> truth_at;
  for (std::size_t p = 0; p < merged.points_base.size(); ++p) {
    const Eigen::Vector3f& q = merged.points_base[p];
    truth_at[{q.x(), q.y(), q.z()}] = labels[merged.view_index[p]].labels[merged.pixel_index[p]];
  }
  // What the camera saw of each truth organ: merged points, trusted ones, kept by cleaning.
  std::map<std::uint32_t, int> seen, trusted, kept;
  for (std::size_t p = 0; p < merged.points_base.size(); ++p) {
    if (!merged.points_base[p].allFinite()) continue;
    const std::uint32_t l = labels[merged.view_index[p]].labels[merged.pixel_index[p]];
    ++seen[l];
    trusted[l] += merged.confidence[p] >= 0.5f;
  }
  constexpr std::uint32_t kUnknown = 0xffffffffu;  // not a merged point (none expected)
  std::map<std::uint32_t, std::map<std::uint32_t, int>> make_up;
  for (const core::LabelledPoint& q : segmented) {
    const auto it = truth_at.find({q.x, q.y, q.z});
    const std::uint32_t truth = it == truth_at.end() ? kUnknown : it->second;
    ++kept[truth];
    ++make_up[q.label][truth];
  }
  const auto name = [](std::uint32_t l) {
    return l == core::kLabelStem ? std::string("stem")
           : core::isLeafLabel(l) ? "leaf" + std::to_string(l - core::kLabelLeafBase)
           : l == kUnknown ? std::string("?") : std::string("bg");
  };
  for (const auto& [l, n] : seen) {
    if (l != core::kLabelBackground) std::printf("   truth %-6s merged %d, trusted %d, kept %d\n", name(l).c_str(), n, trusted[l], kept[l]);
  }
  for (const auto& [measured, truths] : make_up) {
    std::printf("   measured %-6s <-", name(measured).c_str());
    for (const auto& [t, n] : truths) std::printf(" %s %d", name(t).c_str(), n);
    std::printf("\n");
  }
}

int main(int argc, char** argv) {
  const Options opt = parseOptions(argc, argv);
  const fs::path dir = fs::temp_directory_path() / ("phenoarm_bench_breakdown_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  core::NullProgress quiet;

  std::vector<double> oracle_trusted, oracle_all, oracle_whorl, pipeline_err, pipeline_whorl;
  std::vector<double> stem_err, reach_min, reach_max, base_dz_mm, base_dr_mm, diameter_mm, width_err, area_err;
  const std::vector<float> kConf = {0.5f, 0.3f, 0.1f, 0.0f};
  std::vector<std::vector<double>> reach_near(kConf.size());
  int missed = 0, missed_whorl = 0, spurious = 0, truth_total = 0;
  for (int i = 0; i < opt.plants; ++i) {
    devices::sim::SimulatedSessionParams sim;
    const auto seed = static_cast<std::uint64_t>(opt.seed + i);
    sim.views.elevation_deg = opt.elevation_deg;
    sim.views.distance_m = opt.distance_m;
    sim.views.look_at_height_m = opt.look_at_m;
    auto plant = bench::simulatePlant(sim, seed, dir);
    if (!plant) {
      std::fprintf(stderr, "simulation failed: %s\n", plant.error().message.c_str());
      return 1;
    }
    const core::LoadedSession& session = plant->session;
    const core::PlantTruth& truth = plant->truth;
    std::vector<core::LabelImage> labels;
    for (std::size_t v = 0; v < session.views.size(); ++v) {
      char name[64];
      std::snprintf(name, sizeof name, "truth/view_%02zu_labels.pcd", v);
      auto l = core::readLabelPcd(plant->dir / name);
      if (!l) return 1;
      labels.push_back(std::move(*l));
    }
    const core::MergedCloud merged = core::mergeViews(session, {});

    // Oracle: each truth leaf's own points, skeleton anchored at the true base.
    for (const core::LeafTruth& leaf : truth.leaves) {
      std::vector<Eigen::Vector3f> trusted, all;
      for (std::size_t p = 0; p < merged.points_base.size(); ++p) {
        if (labels[merged.view_index[p]].labels[merged.pixel_index[p]] != core::leafLabel(leaf.index)) continue;
        all.push_back(merged.points_base[p]);
        if (merged.confidence[p] >= 0.5f) trusted.push_back(merged.points_base[p]);
      }
      const bool whorl = leaf.index == static_cast<int>(truth.leaves.size());
      core::LeafBaseHint hint;
      hint.anchor_base = leaf.base_base;
      core::LeafSkeletonParams sp;
      sp.max_tip_extension_m = 0;
      // How far along the true midrib the trusted points reach, from the base and the tip.
      if (!trusted.empty() && leaf.midrib_base.size() >= 2) {
        double lo = 1e9, hi = -1e9;
        for (const auto& q : trusted) {
          const double a = core::projectOntoSkeleton(leaf.midrib_base, q.cast<double>()).arc_m;
          lo = std::min(lo, a);
          hi = std::max(hi, a);
        }
        if (!whorl) {
          reach_min.push_back(lo / leaf.length_m * 100);
          reach_max.push_back((hi - leaf.length_m) / leaf.length_m * 100);
        }
      }
      // Reach of the samples lying on the leaf (within its half width + 5 mm of the true
      // midrib), by confidence threshold: what a perfect mixed-pixel filter could keep.
      if (!whorl && leaf.midrib_base.size() >= 2) {
        for (std::size_t c = 0; c < kConf.size(); ++c) {
          double hi = 0;
          for (std::size_t p = 0; p < merged.points_base.size(); ++p) {
            if (merged.confidence[p] < kConf[c]) continue;
            if (labels[merged.view_index[p]].labels[merged.pixel_index[p]] != core::leafLabel(leaf.index)) continue;
            const auto pr = core::projectOntoSkeleton(leaf.midrib_base, merged.points_base[p].cast<double>());
            if (pr.offset.norm() > 0.5 * leaf.width_m + 0.005) continue;
            hi = std::max(hi, pr.arc_m);
          }
          reach_near[c].push_back((hi - leaf.length_m) / leaf.length_m * 100);
          if (opt.verbose && c + 1 == kConf.size() && hi < 0.9 * leaf.length_m) {
            const Eigen::Vector3d seen = core::pointAtArc(leaf.midrib_base, hi);
            std::printf("   short leaf %d len %.0f reach %.0f%%: seen-end (%.3f %.3f %.3f) tip (%.3f %.3f %.3f) base z %.3f\n",
                        leaf.index, leaf.length_m * 1000, hi / leaf.length_m * 100, seen.x(), seen.y(), seen.z(),
                        leaf.tip_base.x(), leaf.tip_base.y(), leaf.tip_base.z(), leaf.base_base.z());
          }
        }
      }
      for (auto* set : {&trusted, &all}) {
        auto sk = core::fitLeafSkeleton(*set, hint, sp);
        if (!sk) continue;
        const double e = (sk->length_m - leaf.length_m) / leaf.length_m * 100;
        if (whorl && set == &trusted) oracle_whorl.push_back(e);
        if (!whorl) (set == &trusted ? oracle_trusted : oracle_all).push_back(e);
      }
    }

    // The pipeline, leaves matched by position.
    auto out = core::runPipeline(session, opt.pipeline, quiet);
    if (!out) return 1;
    const core::PlantTraits& t = out->traits.traits;
    const core::PlantEvaluation ev = core::evaluatePlant(t, truth);
    truth_total += truth.leaf_count;
    spurious += ev.spurious_leaves;
    std::vector<bool> found(truth.leaves.size() + 1, false);
    for (const core::LeafMatch& m : ev.matches) {
      found[m.truth_index] = true;
      const core::LeafTruth& lt = truth.leaves[m.truth_index - 1];
      const core::LeafTraits& lm = t.leaves[m.measured_index - 1];
      if (!lm.length_m) continue;
      const double e = (*lm.length_m - lt.length_m) / lt.length_m * 100;
      if (m.truth_index != static_cast<int>(truth.leaves.size())) {
        if (lm.width_m) width_err.push_back((*lm.width_m - lt.width_m) / lt.width_m * 100);
        if (opt.verbose && lm.width_m && std::abs(*lm.width_m - lt.width_m) > 0.5 * lt.width_m)
          std::printf("   plant %d leaf %d: width %.1f mm, truth %.1f mm (length %.0f mm, %zu points)\n", i, m.truth_index,
                      *lm.width_m * 1000, lt.width_m * 1000, lt.length_m * 1000, lm.points);
        if (lm.area_m2) area_err.push_back((*lm.area_m2 - lt.area_m2) / lt.area_m2 * 100);
        base_dz_mm.push_back((lm.base_base.z() - lt.base_base.z()) * 1000);
        base_dr_mm.push_back((lm.base_base - lt.base_base).head<2>().norm() * 1000);
      }
      (m.truth_index == static_cast<int>(truth.leaves.size()) ? pipeline_whorl : pipeline_err).push_back(e);
      if (opt.verbose && std::abs(e) > 15)
        std::printf("   plant %d leaf %d/%zu: %+.0f %% (truth %.0f mm, %zu points, base dz %+.0f mm, tip %.0f mm off)\n", i,
                    m.truth_index, truth.leaves.size(), e, lt.length_m * 1000, lm.points,
                    (lm.base_base.z() - lt.base_base.z()) * 1000, (lm.tip_base - lt.tip_base).norm() * 1000);
    }
    for (std::size_t k = 1; k < found.size(); ++k) {
      if (found[k]) continue;
      ++missed;
      missed_whorl += k == truth.leaves.size();
    }
    if (t.stem_diameter_m) diameter_mm.push_back((*t.stem_diameter_m - truth.stem_diameter_m) * 1000);
    if (t.stem_height_m) stem_err.push_back((*t.stem_height_m - truth.stem_height_m) / truth.stem_height_m * 100);
    if (opt.verbose >= 2) {
      printComposition(out->segmented, merged, labels);
      std::printf("   truth bases z:");
      for (const core::LeafTruth& leaf : truth.leaves) std::printf(" %.3f", leaf.base_base.z());
      std::printf("\n");
    }
    if (opt.verbose) {
      std::printf("plant %d V%d: truth %d measured %d missed", i, static_cast<int>(devices::sim::growthStageForSeed(seed)), truth.leaf_count,
                  t.leaf_count);
      for (std::size_t k = 1; k < found.size(); ++k)
        if (!found[k]) std::printf(" %zu(%.0fmm)", k, truth.leaves[k - 1].length_m * 1000);
      std::printf(" spurious %d stem %.0f/%.0f mm\n", ev.spurious_leaves, t.stem_height_m.value_or(0) * 1000,
                  truth.stem_height_m * 1000);
    }
  }
  fs::remove_all(dir);

  std::printf("leaf-length error breakdown over %d simulated plants (signed: + too long)\n", opt.plants);
  printSigned("oracle points, trusted (conf >= 0.5), collared", oracle_trusted);
  printSigned("oracle points, all incl. mixed, collared", oracle_all);
  printSigned("oracle points, trusted, whorl", oracle_whorl);
  printSigned("trusted points: first arc position / length", reach_min);
  printSigned("trusted points: (last arc position - length)/length", reach_max);
  for (std::size_t c = 0; c < kConf.size(); ++c) {
    char title[96];
    std::snprintf(title, sizeof title, "tip reach of on-leaf samples, conf >= %.1f", kConf[c]);
    printSigned(title, reach_near[c]);
  }
  printSigned("pipeline, collared leaves", pipeline_err);
  printSigned("pipeline, whorl", pipeline_whorl);
  printSigned("pipeline, stem height", stem_err);
  printSigned("pipeline, collared leaf width", width_err);
  printSigned("pipeline, collared leaf area", area_err);
  printSigned("pipeline, collared base z error (mm, not %)", base_dz_mm);
  printSigned("pipeline, collared base xy distance (mm, not %)", base_dr_mm);
  printSigned("pipeline, stem diameter error (mm, not %)", diameter_mm);
  std::printf("  truth leaves %d, missed %d (of them whorl %d), spurious %d\n", truth_total, missed, missed_whorl,
              spurious);
  return 0;
}
