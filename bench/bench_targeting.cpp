// SPDX-License-Identifier: GPL-3.0-or-later
// bench-targeting: the leaf-imaging targeting error, against the thesis's 12 mm across /
// 23 mm along the midrib (its probing figures; the target: median <= 5 mm in both).
// For each simulated plant: a noisy ToF session is simulated and processed by the pipeline;
// each collared leaf the pipeline found (matched to its truth leaf) gets the leaf target
// frame and the DSLR pose leaf imaging plans for it (planDslrLeafPose with the safety config,
// keep-out, mounting and tilt search imageLeaves uses, from melfa-sim's power-up joints).
// The camera's optical axis is then cast against the TRUE leaf surface (the simulator's leaf
// mesh), and the hit is measured against the true leaf centre (the arc-length midpoint of the
// true midrib) in the true leaf's axes (bench/leaf_centre_truth.h, shared with bench-probing).
// Printed:
// - the frame centre vs the true centre without any pose (comparable with bench-probing's
//   "pipeline target" table), before (thesis: skeleton midpoint) and after leafTargetFrame's
//   end-bias correction (LeafFrameOptions::base_overshoot_m, tip_shortfall_m);
// - the axis hit with the pose along the estimated normal (every leaf with a frame) and with
//   the pose imaging chose (the reachable leaves, tilted up to 40 deg), and with imaging's own
//   choice of leaves (top two with a frame, the next lower one when one is out of reach);
// - a breakdown of the along-midrib error of the centre: its sign, the base and tip position
//   errors along the true midrib, the leaf-length error, lost tips, stage and leaf rank;
// - the share of the top-2 leaves reachable for imaging at 0 / 20 / 40 deg maximum tilt, in
//   the default station and in bench-probing's (pot at x = 0.45 m, table at z = -0.20 m).
//   The second layout reuses each plant's pipeline result moved with the pot (the views are
//   planned around the pot, so only the table and the wall behind the plant would change).
// The end biases were measured here on seeds 1..40; report figures on other seeds (--seed 101).
// Usage: bench-targeting [--plants N] [--seed S] [--verbose 1] [--dump FILE]
//        (default 40 plants from seed 1; --dump writes one JSON line per matched leaf with the
//        measured skeleton and the true midrib, for offline analysis)
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/leaf_centre_truth.h"
#include "bench/simulated_plant.h"
#include "core/leaf_skeleton.h"
#include "core/pipeline.h"
#include "core/trait_evaluation.h"
#include "devices/acquisition/dslr_leaf_pose.h"
#include "devices/acquisition/leaf_imaging.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/arm/melfa_controller_sim.h"
#include "devices/sim/ray_caster.h"

namespace {

using namespace phenoarm;
using namespace phenoarm::devices;
using bench::Components;
using bench::mean;
using bench::quantile;
namespace fs = std::filesystem;

struct Options {
  int plants = 40;
  int seed = 1;
  bool verbose = false;
  std::string dump;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--plants")) o.plants = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) o.seed = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--verbose")) o.verbose = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--dump")) o.dump = argv[i + 1];
  }
  return o;
}

/// A station layout: where the pot stands and the table under it.
struct Layout {
  const char* name;
  sim::SceneParams scene;
};

std::vector<Layout> layouts() {
  Layout probing{"bench-probing's (pot x 0.45 m, table z -0.20 m)", acquisitionSceneParams()};
  probing.scene.pot_center_xy = Eigen::Vector2d(0.45, 0.0);
  probing.scene.table_height_m = -0.20;
  return {{"default (pot x 0.80 m, table z -0.40 m)", acquisitionSceneParams()}, probing};
}

/// The same measured plant with every position moved by `d` (its pot moved).
core::PlantTraits shifted(core::PlantTraits t, const Eigen::Vector3d& d) {
  t.soil_height_m += d.z();
  for (core::LeafTraits& l : t.leaves) {
    l.base_base += d;
    l.tip_base += d;
    l.center_base += d;
    for (Eigen::Vector3d& p : l.skeleton_base) p += d;
  }
  return t;
}

/// What imageLeaves plans a processed plant's DSLR poses with (leafImagingPlanner), and the
/// viewpoint it turns the leaf normals towards.
struct ImagingPlanner {
  LeafImagingPlanner planner;
  Eigen::Vector3d viewpoint;
};

ImagingPlanner imagingPlanner(const StationConfig& station, const core::PlantTraits& traits,
                              const core::Pose& mounting, double max_tilt_deg) {
  LeafImagingOptions o;
  o.pose.max_tilt_deg = max_tilt_deg;
  return {leafImagingPlanner(station, traits, mounting, o), o.viewpoint_base};
}

/// The top `count` leaves with a frame planned in turn as imageLeaves plans them (each from
/// the joints of the previous reachable pose); with next_lower, lower leaves stand in for
/// unreachable ones until `count` are reachable. Leaf index -> plan.
std::map<int, DslrLeafPose> planImaging(const ImagingPlanner& p, const core::PlantTraits& traits,
                                        int count, bool next_lower) {
  const int n = next_lower ? static_cast<int>(traits.leaves.size()) : count;
  JointVector joints = MelfaSimOptions{}.start_joints;
  std::map<int, DslrLeafPose> out;
  int have = 0;
  for (const LeafChoice& c : chooseLeavesToImage(traits, n, p.viewpoint)) {
    if (have >= count) break;
    if (!c.frame) continue;
    DslrLeafPose plan = p.planner.plan(*c.frame, joints);
    if (plan.reachable()) {
      joints = *plan.joints;
      ++have;
    }
    out[c.leaf_index] = std::move(plan);
  }
  return out;
}

/// The mesh of one label (a leaf) out of the plant's mesh.
sim::Mesh labelMesh(const sim::Mesh& m, std::uint32_t label) {
  sim::Mesh out;
  out.vertices = m.vertices;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.labels[t] != label) continue;
    out.triangles.push_back(m.triangles[t]);
    out.labels.push_back(label);
    out.reflectivity.push_back(m.reflectivity[t]);
  }
  return out;
}

/// Where a camera's optical axis meets the true leaf.
struct AxisHit {
  Eigen::Vector3d point;  ///< on the leaf; on a miss, the axis point nearest the true centre
  bool on_leaf = false;
  bool occluded = false;  ///< another organ lies on the axis before the leaf
};

AxisHit castAxis(const core::Pose& T_base_dslr, const sim::RayCaster& leaf,
                 const sim::RayCaster& plant, const sim::Mesh& plant_mesh, std::uint32_t label,
                 const Eigen::Vector3d& true_centre) {
  const Eigen::Vector3d o = T_base_dslr.translation();
  const Eigen::Vector3d u = T_base_dslr.linear().col(2);
  AxisHit h;
  const auto hit = leaf.intersect(o.cast<float>(), u.cast<float>(), 0.0f, 2.0f);
  if (!hit) {
    h.point = o + std::max(0.0, (true_centre - o).dot(u)) * u;
    return h;
  }
  h.on_leaf = true;
  h.point = o + static_cast<double>(hit->distance) * u;
  const auto first = plant.intersect(o.cast<float>(), u.cast<float>(), 0.0f, hit->distance - 1e-3f);
  h.occluded = first && plant_mesh.labels[first->triangle] != label;
  return h;
}

/// Arc position along the true midrib extended straight by `ext` beyond both ends, from the
/// true base: negative before the base, above the length beyond the tip.
double arcOnTruth(const std::vector<Eigen::Vector3d>& midrib, const Eigen::Vector3d& p) {
  constexpr double kExt = 0.2;
  const std::size_t n = midrib.size();
  std::vector<Eigen::Vector3d> ext;
  ext.push_back(midrib[0] - kExt * (midrib[1] - midrib[0]).normalized());
  ext.insert(ext.end(), midrib.begin(), midrib.end());
  ext.push_back(midrib[n - 1] + kExt * (midrib[n - 1] - midrib[n - 2]).normalized());
  return core::projectOntoSkeleton(ext, p).arc_m - kExt;
}

/// One matched collared leaf.
struct LeafRecord {
  std::uint64_t seed = 0;
  int stage = 0;
  int rank = 0;  ///< 1 = the highest collared leaf
  bool has_frame = false;
  bool reachable = false;
  bool imaged = false;  ///< among imaging's own choice (top 2, next lower when out of reach)
  double tilt_deg = 0;
  bench::TrueLeafAxes axes;
  Eigen::Vector3d midpoint_err = Eigen::Vector3d::Zero();  ///< skeleton midpoint - true centre
  Eigen::Vector3d frame_err = Eigen::Vector3d::Zero();     ///< frame centre - true centre
  AxisHit nominal, chosen;
  // Along the true midrib, mm, signed (+ towards the tip).
  double base_mm = 0, tip_mm = 0, length_err_mm = 0, true_length_mm = 0;
  double midpoint_arc_mm = 0, frame_arc_mm = 0;  ///< arc position - half the true length
};

double signedAlong(const Eigen::Vector3d& e, const bench::TrueLeafAxes& a) {
  return e.dot(a.along) * 1e3;
}

/// Pearson correlation of x and y.
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double mx = mean(x), my = mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
}

void printSignedRow(const char* name, const std::vector<double>& v) {
  std::vector<double> a;
  for (double x : v) a.push_back(std::fabs(x));
  std::printf(
      "  %-46s n %3zu  signed median %+7.2f mean %+7.2f   |abs| median %6.2f mean %6.2f p90 "
      "%6.2f\n",
      name, v.size(), quantile(v, 0.5), mean(v), quantile(a, 0.5), mean(a), quantile(a, 0.9));
}

/// The signed along-midrib error of the centre (frame or midpoint) over a subset of leaves.
void printGroup(const char* name, const std::vector<const LeafRecord*>& g, bool frame) {
  std::vector<double> v;
  for (const LeafRecord* r : g)
    v.push_back(signedAlong(frame ? r->frame_err : r->midpoint_err, r->axes));
  printSignedRow(name, v);
}

void printBreakdown(const std::vector<LeafRecord>& leaves, bool frame) {
  std::vector<const LeafRecord*> all;
  for (const LeafRecord& r : leaves)
    if (r.has_frame) all.push_back(&r);
  std::vector<double> along, base, tip, len, arc, ends, rest;
  for (const LeafRecord* r : all) {
    along.push_back(signedAlong(frame ? r->frame_err : r->midpoint_err, r->axes));
    base.push_back(r->base_mm);
    tip.push_back(r->tip_mm);
    len.push_back(r->length_err_mm);
    const double c = frame ? r->frame_arc_mm : r->midpoint_arc_mm;
    arc.push_back(c);
    ends.push_back((r->base_mm + r->tip_mm) / 2);
    rest.push_back(c - (r->base_mm + r->tip_mm) / 2);
  }
  std::printf("  signed errors along the true midrib, mm (+ = towards the tip):\n");
  printSignedRow("centre (in the true axes at the centre)", along);
  printSignedRow("centre (arc position on the true midrib)", arc);
  printSignedRow("measured base (arc position)", base);
  printSignedRow("measured tip (arc position - true length)", tip);
  printSignedRow("leaf length (measured - true)", len);
  printSignedRow("half the end errors, (base + tip) / 2", ends);
  printSignedRow(frame ? "rest: arc position - (base + tip) / 2 (+ shift)"
                       : "rest: arc position - (base + tip) / 2",
                 rest);
  int toward_tip = 0;
  for (double a : along) toward_tip += a > 0;
  std::printf("  centres past the true centre towards the tip: %d of %zu\n", toward_tip,
              along.size());
  std::printf(
      "  correlation of the centre's signed along error with: base %+.2f, tip %+.2f, length "
      "%+.2f\n",
      correlation(along, base), correlation(along, tip), correlation(along, len));
  std::vector<const LeafRecord*> lost, kept;
  for (const LeafRecord* r : all) (r->tip_mm < -20 ? lost : kept).push_back(r);
  printGroup("tip lost (measured tip > 20 mm short)", lost, frame);
  printGroup("tip found (within 20 mm or beyond)", kept, frame);
  for (int stage = 2; stage <= 5; ++stage) {
    std::vector<const LeafRecord*> g;
    for (const LeafRecord* r : all)
      if (r->stage == stage) g.push_back(r);
    const std::string name = "stage V" + std::to_string(stage);
    printGroup(name.c_str(), g, frame);
  }
  for (int rank = 1; rank <= 4; ++rank) {
    std::vector<const LeafRecord*> g;
    for (const LeafRecord* r : all)
      if (rank < 4 ? r->rank == rank : r->rank >= rank) g.push_back(r);
    const std::string name = rank < 4
                                 ? "leaf rank " + std::to_string(rank) + " from the top (collared)"
                                 : std::string("leaf rank 4 and lower");
    printGroup(name.c_str(), g, frame);
  }
}

nlohmann::json toJson(const std::vector<Eigen::Vector3d>& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const Eigen::Vector3d& q : p) a.push_back({q.x(), q.y(), q.z()});
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parseOptions(argc, argv);
  const fs::path dir =
      fs::temp_directory_path() / ("phenoarm_bench_targeting_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  core::NullProgress quiet;
  std::ofstream dump;
  if (!opt.dump.empty()) dump.open(opt.dump);

  const std::vector<Layout> station_layouts = layouts();
  const std::vector<double> kTilts{0, 20, 40};
  // [layout][tilt]: top-2 leaves with a frame, and how many of them are reachable.
  std::vector<std::vector<int>> top2(station_layouts.size(), std::vector<int>(kTilts.size(), 0));
  std::vector<std::vector<int>> top2_reach = top2, plants_two = top2;

  sim::SimulatedSessionParams params;  // the default layout: imaging's station
  const StationConfig station = simulatedStationConfig(params.scene);
  std::vector<LeafRecord> leaves;
  std::vector<double> whorl_midpoint_mm, whorl_frame_mm;  // signed, along the true midrib
  int truth_collared = 0, matched = 0, whorl_imaged = 0, imaged_total = 0;
  std::map<double, int> by_tilt;
  for (int i = 0; i < opt.plants; ++i) {
    const auto seed = static_cast<std::uint64_t>(opt.seed + i);
    auto plant = bench::simulatePlant(params, seed, dir);
    if (!plant) {
      std::fprintf(stderr, "simulation failed: %s\n", plant.error().message.c_str());
      return 1;
    }
    const sim::MaizePlant truth_plant = bench::regeneratePlant(params, seed, station);
    const sim::RayCaster plant_caster(truth_plant.mesh);
    auto out = core::runPipeline(plant->session, core::PipelineParams{}, quiet);
    if (!out) return 1;
    const core::PlantTraits& measured = out->traits.traits;
    const core::PlantEvaluation ev = core::evaluatePlant(measured, plant->truth);
    const int whorl_index = static_cast<int>(plant->truth.leaves.size());
    truth_collared += whorl_index - 1;
    LeafImagingOptions imaging;
    auto mounting = leafImagingMounting(plant->session.manifest, imaging);
    if (!mounting) {
      std::fprintf(stderr, "%s\n", mounting.error().message.c_str());
      return 1;
    }

    // Imaging as it runs: top 2, next lower when out of reach, tilts to 40 deg.
    const ImagingPlanner planner = imagingPlanner(station, measured, *mounting, 40);
    const std::map<int, DslrLeafPose> imaging_plan = planImaging(planner, measured, 2, true);
    for (const auto& [index, plan] : imaging_plan) {
      if (!plan.reachable()) continue;
      ++imaged_total;
      for (const core::LeafTraits& l : measured.leaves)
        if (l.index == index && l.whorl) ++whorl_imaged;
    }
    // Layouts: the top 2 only, at each tilt limit.
    for (std::size_t L = 0; L < station_layouts.size(); ++L) {
      const StationConfig st = simulatedStationConfig(station_layouts[L].scene);
      const core::PlantTraits moved =
          shifted(measured, st.plant_base_base - station.plant_base_base);
      for (std::size_t k = 0; k < kTilts.size(); ++k) {
        const ImagingPlanner p = imagingPlanner(st, moved, *mounting, kTilts[k]);
        int reach = 0;
        for (const auto& [index, plan] : planImaging(p, moved, 2, false)) {
          ++top2[L][k];
          reach += plan.reachable();
        }
        top2_reach[L][k] += reach;
        plants_two[L][k] += reach == 2;
      }
    }

    for (const core::LeafMatch& m : ev.matches) {
      const core::LeafTruth& tl = plant->truth.leaves[static_cast<std::size_t>(m.truth_index - 1)];
      const core::LeafTraits* ml = nullptr;
      for (const auto& l : measured.leaves)
        if (l.index == m.measured_index) ml = &l;
      if (!ml || ml->skeleton_base.size() < 2) continue;
      const auto axes = bench::trueAxes(tl, truth_plant.mesh);
      if (!axes) continue;
      const bool whorl = m.truth_index == whorl_index || ml->whorl;
      if (whorl) {
        // The rolled whorl leaf has no flat centre: only its centre's place along the midrib.
        const Eigen::Vector3d mid = polylineMidpoint(ml->skeleton_base);
        whorl_midpoint_mm.push_back(arcOnTruth(tl.midrib_base, mid) * 1e3 - tl.length_m * 1e3 / 2);
        LeafFrameOptions fo;
        fo.viewpoint_base = planner.viewpoint;
        if (auto f = leafTargetFrame(*ml, fo))
          whorl_frame_mm.push_back(arcOnTruth(tl.midrib_base, f->center()) * 1e3 -
                                   tl.length_m * 1e3 / 2);
        continue;
      }
      ++matched;
      LeafRecord r;
      r.seed = seed;
      r.stage = static_cast<int>(sim::growthStageForSeed(seed));
      r.rank = whorl_index - m.truth_index;
      r.axes = *axes;
      r.midpoint_err = polylineMidpoint(ml->skeleton_base) - axes->centre;
      r.true_length_mm = tl.length_m * 1e3;
      r.base_mm = arcOnTruth(tl.midrib_base, ml->skeleton_base.front()) * 1e3;
      r.tip_mm = arcOnTruth(tl.midrib_base, ml->skeleton_base.back()) * 1e3 - r.true_length_mm;
      r.length_err_mm = core::polylineLength(ml->skeleton_base) * 1e3 - r.true_length_mm;
      r.midpoint_arc_mm = arcOnTruth(tl.midrib_base, polylineMidpoint(ml->skeleton_base)) * 1e3 -
                          r.true_length_mm / 2;
      LeafFrameOptions fo;
      fo.viewpoint_base = planner.viewpoint;
      auto frame = leafTargetFrame(*ml, fo);
      if (dump.is_open()) {
        nlohmann::json j;
        j["seed"] = seed;
        j["stage"] = r.stage;
        j["rank"] = r.rank;
        j["truth_index"] = m.truth_index;
        j["true_length_m"] = tl.length_m;
        j["true_width_m"] = tl.width_m;
        j["true_midrib"] = toJson(tl.midrib_base);
        j["skeleton"] = toJson(ml->skeleton_base);
        j["length_m"] = ml->length_m.value_or(0);
        j["width_m"] = ml->width_m.value_or(0);
        j["area_m2"] = ml->area_m2.value_or(0);
        j["points"] = ml->points;
        j["true_along"] = {axes->along.x(), axes->along.y(), axes->along.z()};
        j["true_across"] = {axes->across.x(), axes->across.y(), axes->across.z()};
        dump << j.dump() << "\n";
      }
      if (!frame) {
        if (opt.verbose)
          std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(seed),
                       frame.error().message.c_str());
        leaves.push_back(r);
        continue;
      }
      r.has_frame = true;
      r.frame_err = frame->center() - axes->centre;
      r.frame_arc_mm = arcOnTruth(tl.midrib_base, frame->center()) * 1e3 - r.true_length_mm / 2;
      const std::uint32_t label = core::leafLabel(tl.index);
      const sim::RayCaster leaf_caster(labelMesh(truth_plant.mesh, label));
      r.nominal = castAxis(dslrPoseAtLeaf(*frame, planner.planner.pose.standoff_m), leaf_caster,
                           plant_caster, truth_plant.mesh, label, axes->centre);
      if (opt.verbose && !r.nominal.on_leaf)
        std::fprintf(
            stderr,
            "seed %llu leaf %d: the axis along the estimated normal misses the true leaf; centre "
            "off "
            "by %.1f mm (%.1f along the normal), normals %.0f deg apart, true width %.0f mm\n",
            static_cast<unsigned long long>(seed), tl.index, r.frame_err.norm() * 1e3,
            r.frame_err.dot(axes->normal) * 1e3,
            std::acos(std::min(1.0, std::fabs(frame->normal().dot(axes->normal)))) * 180 /
                3.14159265,
            tl.width_m * 1e3);
      // The pose imaging chooses for this leaf, planned from the power-up joints.
      const DslrLeafPose plan =
          planner.planner.plan(*frame, MelfaSimOptions{}.start_joints);
      const auto it = imaging_plan.find(ml->index);
      r.imaged = it != imaging_plan.end() && it->second.reachable();
      // Imaging plans each leaf from the previous one's joints; its pose is the one imaged.
      const DslrLeafPose& used = r.imaged ? it->second : plan;
      r.reachable = used.reachable();
      if (r.reachable) {
        r.tilt_deg = used.tilt_deg;
        ++by_tilt[used.tilt_deg];
        r.chosen = castAxis(used.T_base_dslr, leaf_caster, plant_caster, truth_plant.mesh, label,
                            axes->centre);
      }
      leaves.push_back(r);
    }
    std::fprintf(stderr, "plant %d/%d (seed %llu) done\n", i + 1, opt.plants,
                 static_cast<unsigned long long>(seed));
  }
  fs::remove_all(dir);

  std::printf(
      "leaf-imaging targeting over %d simulated plants (V2..V5, seeds %d..%d), default station\n",
      opt.plants, opt.seed, opt.seed + opt.plants - 1);
  int with_frame = 0, reachable = 0;
  for (const LeafRecord& r : leaves) {
    with_frame += r.has_frame;
    reachable += r.reachable;
  }
  std::printf(
      "collared truth leaves %d, matched by the pipeline %d, with a target frame %d, reachable "
      "%d\n",
      truth_collared, matched, with_frame, reachable);
  for (const auto& [tilt, n] : by_tilt)
    std::printf("  reachable with the optical axis tilted %2.0f deg from the normal: %d\n", tilt,
                n);
  std::printf(
      "imaging's own choice (top 2, next lower when out of reach): %d leaves imaged, %d of them "
      "the whorl leaf (not in the tables below: rolled, no flat centre; see the breakdown)\n\n",
      imaged_total, whorl_imaged);

  Components midpoint, frame, nominal, chosen, imaged;
  int nominal_miss = 0, chosen_miss = 0, imaged_miss = 0, nominal_occ = 0, chosen_occ = 0,
      imaged_occ = 0;
  for (const LeafRecord& r : leaves) {
    if (!r.has_frame) continue;
    midpoint.add(r.midpoint_err, r.axes);
    frame.add(r.frame_err, r.axes);
    nominal.add(r.nominal.point - r.axes.centre, r.axes);
    nominal_miss += !r.nominal.on_leaf;
    nominal_occ += r.nominal.occluded;
    if (!r.reachable) continue;
    chosen.add(r.chosen.point - r.axes.centre, r.axes);
    chosen_miss += !r.chosen.on_leaf;
    chosen_occ += r.chosen.occluded;
    if (!r.imaged) continue;
    imaged.add(r.chosen.point - r.axes.centre, r.axes);
    imaged_miss += !r.chosen.on_leaf;
    imaged_occ += r.chosen.occluded;
  }
  bench::printTable(
      "centre without a pose, before: the skeleton midpoint (thesis) vs the true centre", midpoint);
  bench::printTable(
      "centre without a pose, after: the leaf target frame's centre vs the true centre", frame);
  std::printf("\n");
  bench::printTable(
      "optical axis along the estimated normal (every leaf with a frame) on the true leaf",
      nominal);
  std::printf(
      "  axis missed the true leaf: %d (distance taken to the axis point nearest the centre); "
      "another "
      "organ in front: %d\n\n",
      nominal_miss, nominal_occ);
  bench::printTable("optical axis of the pose imaging plans (reachable leaves) on the true leaf",
                    chosen);
  std::printf("  missed: %d; another organ in front: %d\n\n", chosen_miss, chosen_occ);
  bench::printTable("optical axis, imaging's own choice of collared leaves (top 2 / next lower)",
                    imaged);
  std::printf("  missed: %d; another organ in front: %d\n\n", imaged_miss, imaged_occ);

  std::printf("why the centre errs along the midrib, before (skeleton midpoint):\n");
  printBreakdown(leaves, false);
  std::printf("after (leaf target frame centre):\n");
  printBreakdown(leaves, true);
  std::printf("the whorl leaf (imaged when no collared leaf is reachable; rolled, so only along its midrib):\n");
  printSignedRow("whorl centre, before (skeleton midpoint)", whorl_midpoint_mm);
  printSignedRow("whorl centre, leaf target frame (not corrected)", whorl_frame_mm);

  std::printf("\nstation layout: share of the top-2 leaves (with a frame) reachable for imaging\n");
  std::printf("  %-50s", "layout \\ max tilt");
  for (double t : kTilts) std::printf("  %5.0f deg        ", t);
  std::printf("\n");
  for (std::size_t L = 0; L < station_layouts.size(); ++L) {
    std::printf("  %-50s", station_layouts[L].name);
    for (std::size_t k = 0; k < kTilts.size(); ++k)
      std::printf("  %3d/%3d %5.1f %%  ", top2_reach[L][k], top2[L][k],
                  top2[L][k] ? 100.0 * top2_reach[L][k] / top2[L][k] : 0.0);
    std::printf("\n  %-50s", "  plants with both top leaves reachable");
    for (std::size_t k = 0; k < kTilts.size(); ++k)
      std::printf("  %3d/%3d %5.1f %%  ", plants_two[L][k], opt.plants,
                  100.0 * plants_two[L][k] / opt.plants);
    std::printf("\n");
  }
  std::printf(
      "  (the top 2 collared leaves: imaging takes the whorl leaf last; the second layout moves each "
      "plant's pipeline result with the pot)\n");
  return 0;
}
