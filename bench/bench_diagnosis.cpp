// SPDX-License-Identifier: GPL-3.0-or-later
// Leaf-diagnosis benchmark on simulated DSLR images: seeded healthy and infected plants
// (severity from mild to strong), each imaged on several leaves and days; trained on the even
// plants, tested on the odd ones. Two renderings:
// - flat: the fronto-parallel 2D leaf renderer (renderSimLeaf; half of the infected plants
//   with symptoms only near the leaf base), the thesis's single centre window against windows
//   along the leaf, one change at a time;
// - 3d: simulated maize plants seen by the station's DSLR from 200 mm along the true normal
//   at the centre of their top leaves (simulatePlantLeafShots, what simulate-leaves --render 3d
//   writes), the texture window side swept, and the thesis's setting.
// 3d first steps from the former defaults to the whole-leaf colour anomaly features, the
// edge split of the leaf mask and angle-averaged GLCM (one change at a time, a table). Both
// renders compare grey-only features with grey + each colour channel (DiagnosisParams::
// colour_channel), with and without the channel's mean/std, in a table at the end.
// Prints accuracy per leaf image and per plant, per severity, next to the thesis's 87.8 %, how
// many images had no usable window, and the time of feature extraction and of the GLCM on a
// 512 x 512 window (against scikit-image when installed). Each model's temperature is fitted
// as 'train' fits it (5-fold cross-validation over the training plants); the held-out plants'
// log loss is printed untempered and tempered, with what the "uncertain" band holds.
//
// usage: bench-diagnosis [plants_per_class=24] [leaves_per_plant=2] [days=3] [seed=1]
//                        [renders=flat,3d]
// renders "3d-quick": the 3d renders' whole-leaf feature table only. Environment:
// PHENOARM_BENCH_CACHE=DIR keeps the 3d renders as PNG for repeated runs;
// PHENOARM_BENCH_LIST_MISSES=1 lists each wrongly called test plant with its leaves' p.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnosis.h"
#include "core/diagnosis_cross_validation.h"
#include "core/glcm.h"
#include "core/haralick_features.h"
#include "core/image_io.h"
#include "core/posterior_temperature.h"
#include "core/session_diagnosis.h"
#include "devices/dslr/sim_dslr.h"
#include "devices/dslr/sim_leaf_centre_shots.h"
#include "devices/sim/seeded_random.h"
#include "tests/core/skimage_reference.h"
#include "tests/support/temp_dir.h"

using namespace phenoarm;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Shot {
  int plant = 0;
  bool infected = false;
  double severity = 0;
  bool base_only = false;
  core::Image8 rgb;
};

const char* severityBin(double s) {
  return s < 0.25 ? "mild (<0.25)" : s < 0.6 ? "moderate" : "strong (>=0.6)";
}

struct Counts {
  int right = 0, total = 0;
  void add(bool ok) {
    right += ok;
    ++total;
  }
  double pct() const { return total ? 100.0 * right / total : 0.0; }
};

/// What a comparison table needs of one evaluate() run.
struct Summary {
  Counts leaf, plant_log;
  std::map<std::string, Counts> leaf_sev, plant_sev_log;
  Counts healthy_leaf, healthy_plant_log;
};

/// The fallback for leaves too narrow for a texture window (core::diagnoseLeafColourOnly),
/// on every held-out image: what a call from the whole-leaf colour features alone is worth.
/// `textures` are the shots' extractions (an error: no window fits).
void reportLeafColourOnly(const core::DiagnosisModel& model, const std::vector<Shot>& shots,
                          const std::vector<core::Result<core::LeafTexture>>& textures) {
  if (!model.params.leaf_colour_anomaly || model.params.colour_channel == core::ColourChannel::None)
    return;
  Counts image, plant, no_window;
  std::map<int, std::vector<core::LeafDiagnosis>> by_plant;
  std::map<int, bool> infected;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const Shot& s = shots[i];
    if (s.plant % 2 == 0) continue;
    auto d = core::diagnoseLeafColourOnly(model, s.rgb);
    if (!d) continue;
    image.add(d->positive == s.infected);
    if (!textures[i]) no_window.add(d->positive == s.infected);
    d->texture = {};
    by_plant[s.plant].push_back(std::move(*d));
    infected[s.plant] = s.infected;
  }
  for (const auto& [p, leaves] : by_plant) {
    auto call = core::diagnosePlant(model, leaves, core::PosteriorCombination::MeanLogProbability);
    if (call) plant.add(call->positive == infected[p]);
  }
  std::printf(
      "  whole-leaf colour only (the fallback without a window): per image %5.1f %% (n=%d), per "
      "plant %5.1f %% (n=%d); on the images without a window %5.1f %% (n=%d)\n",
      image.pct(), image.total, plant.pct(), plant.total, no_window.pct(), no_window.total);
}

Summary evaluate(const char* label, const std::vector<Shot>& shots,
                 const core::DiagnosisParams& params, int plants) {
  // Features once; train on even plants' windows.
  core::TrainingSet train;
  train.classes = {"healthy", "infected"};
  double feat_ms = 0;
  int feat_n = 0;
  std::vector<core::Result<core::LeafTexture>> textures;
  textures.reserve(shots.size());
  for (const auto& s : shots) {
    const auto t0 = Clock::now();
    textures.push_back(core::extractLeafTexture(s.rgb, params));
    feat_ms += msSince(t0);
    ++feat_n;
  }
  int failed = 0;
  std::string first_failure;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (!textures[i]) {
      if (failed++ == 0) first_failure = textures[i].error().message;
      continue;
    }
    if (shots[i].plant % 2 != 0) continue;
    if (train.feature_names.empty()) train.feature_names = textures[i]->feature_names;
    for (const auto& f : textures[i]->features) {
      train.x.push_back(f);
      train.y.push_back(shots[i].infected ? 1 : 0);
    }
    ++train.images;
  }
  auto model = core::trainDiagnosis(train, params);
  if (!model) {
    std::printf("%s: training failed: %s\n", label, model.error().message.c_str());
    return {};
  }
  // The temperature as 'train' fits it: 5-fold cross-validation over the training plants.
  std::vector<core::LabelledLeaf> train_leaves;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (shots[i].plant % 2 != 0 || !textures[i]) continue;
    train_leaves.push_back({std::to_string(i), std::to_string(shots[i].plant),
                            shots[i].infected ? 1 : 0, textures[i]->features});
  }
  auto cv = core::crossValidateDiagnosis(train_leaves, train.classes, train.feature_names, params,
                                         model->positive_class, 5);
  auto fit = cv ? core::fitTemperature(cv->log_odds, cv->truth_positive)
                : core::Result<core::TemperatureFit>(cv.error());
  if (fit) model->temperature = fit->temperature;
  Counts leaf_all, healthy_leaf;
  std::map<std::string, Counts> leaf_sev, plant_sev_p, plant_sev_l;
  std::map<bool, Counts> leaf_base;
  std::map<int, std::vector<core::LeafDiagnosis>> by_plant;
  std::map<int, const Shot*> plant_info;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const auto& s = shots[i];
    if (s.plant % 2 == 0 || !textures[i]) continue;
    core::LeafDiagnosis d;
    for (const auto& f : textures[i]->features)
      d.window_posteriors.push_back(model->classifier.posterior(f));
    d.posterior = core::applyTemperature(
        core::combinePosteriors(d.window_posteriors, params.combine_windows).value(),
        model->temperature);
    d.p_positive = d.posterior[1];
    d.positive = d.p_positive > 0.5;
    const bool ok = d.positive == s.infected;
    leaf_all.add(ok);
    if (s.infected) {
      leaf_sev[severityBin(s.severity)].add(ok);
      leaf_base[s.base_only].add(ok);
    } else {
      healthy_leaf.add(ok);
    }
    by_plant[s.plant].push_back(std::move(d));
    plant_info[s.plant] = &s;
  }
  Counts plant_p, plant_l, healthy_p, healthy_l;
  // Calibration on the held-out plants: log loss untempered and tempered, and what the
  // "uncertain" band (core::SessionDiagnosisParams::uncertain_margin about 0.5) holds.
  const double margin = core::SessionDiagnosisParams{}.uncertain_margin;
  std::vector<double> plant_log_odds;  // untempered
  std::vector<bool> plant_infected;
  int band = 0, band_misses = 0, misses = 0, confident = 0, confident_right = 0;
  for (const auto& [plant, leaves] : by_plant) {
    const Shot& s = *plant_info[plant];
    const auto p = core::diagnosePlant(*model, leaves, core::PosteriorCombination::MeanProbability);
    const auto l =
        core::diagnosePlant(*model, leaves, core::PosteriorCombination::MeanLogProbability);
    const bool okp = p->positive == s.infected, okl = l->positive == s.infected;
    plant_log_odds.push_back(core::positiveLogOdds(l->posterior, 1) * model->temperature);
    plant_infected.push_back(s.infected);
    misses += !okl;
    if (std::abs(l->p_positive - 0.5) < margin) {
      ++band;
      band_misses += !okl;
    } else {
      ++confident;
      confident_right += okl;
    }
    if (!okl && std::getenv("PHENOARM_BENCH_LIST_MISSES")) {
      std::printf("    miss: plant %d severity %.2f p(infected) %.3g; leaves:", plant, s.severity,
                  l->p_positive);
      for (const auto& d : leaves) std::printf(" %.2g", d.p_positive);
      std::printf("\n");
    }
    plant_p.add(okp);
    plant_l.add(okl);
    if (s.infected) {
      plant_sev_p[severityBin(s.severity)].add(okp);
      plant_sev_l[severityBin(s.severity)].add(okl);
    } else {
      healthy_p.add(okp);
      healthy_l.add(okl);
    }
  }
  std::printf("\n== %s ==\n", label);
  std::printf(
      "  features: %.1f ms per image (segmentation + windows + GLCM + Haralick), %d of %zu "
      "images without a usable window\n",
      feat_ms / feat_n, failed, shots.size());
  if (failed > 0) std::printf("    (first: %s)\n", first_failure.c_str());
  std::printf("  train: %ld images, %zu windows, %zu features per window; test plants: %zu of %d\n",
              train.images, train.x.size(), train.feature_names.size(), by_plant.size(),
              2 * plants);
  std::printf("  per leaf image : accuracy %5.1f %% (n=%d); healthy correct %5.1f %%\n",
              leaf_all.pct(), leaf_all.total, healthy_leaf.pct());
  for (const auto& [bin, c] : leaf_sev)
    std::printf("      infected %-15s %5.1f %% (n=%d)\n", bin.c_str(), c.pct(), c.total);
  std::printf(
      "      infected, symptoms over whole view %5.1f %% (n=%d); base only %5.1f %% (n=%d)\n",
      leaf_base[false].pct(), leaf_base[false].total, leaf_base[true].pct(), leaf_base[true].total);
  std::printf(
      "  per plant, mean probability    : accuracy %5.1f %% (n=%d); healthy correct %5.1f %%\n",
      plant_p.pct(), plant_p.total, healthy_p.pct());
  for (const auto& [bin, c] : plant_sev_p)
    std::printf("      infected %-15s %5.1f %% (n=%d)\n", bin.c_str(), c.pct(), c.total);
  std::printf(
      "  per plant, mean log probability: accuracy %5.1f %% (n=%d); healthy correct %5.1f %%\n",
      plant_l.pct(), plant_l.total, healthy_l.pct());
  for (const auto& [bin, c] : plant_sev_l)
    std::printf("      infected %-15s %5.1f %% (n=%d)\n", bin.c_str(), c.pct(), c.total);
  if (fit && !plant_log_odds.empty()) {
    std::printf(
        "  calibration: temperature %.3g (5-fold CV on the training plants); held-out plants' "
        "mean log loss %.3f -> %.3f\n",
        model->temperature, core::meanLogLoss(plant_log_odds, plant_infected, 1.0),
        core::meanLogLoss(plant_log_odds, plant_infected, model->temperature));
  } else if (!fit) {
    std::printf("  calibration: none (%s)\n", fit.error().message.c_str());
  }
  std::printf(
      "    uncertain (|p - 0.5| < %.2f): %d plants, %d of the %d misses; confident calls right "
      "%.1f %% (%d of %d)\n",
      margin, band, band_misses, misses, confident ? 100.0 * confident_right / confident : 0.0,
      confident_right, confident);
  reportLeafColourOnly(*model, shots, textures);
  return {leaf_all, plant_l, leaf_sev, plant_sev_l, healthy_leaf, healthy_l};
}

/// Per leaf image and per plant (mean log probability), by severity.
void printTable(const char* title, const std::vector<std::pair<std::string, Summary>>& rows) {
  std::printf("\n%s (per leaf image; per plant by mean log probability)\n", title);
  std::printf("  %-30s %7s %7s | %7s %7s %7s %7s %7s\n", "features", "image", "plant", "healthy",
              "mild", "moder.", "strong", "");
  for (const auto& [name, s] : rows) {
    auto sev = [&](const std::map<std::string, Counts>& m, const char* bin) {
      const auto it = m.find(bin);
      return it == m.end() ? 0.0 : it->second.pct();
    };
    std::printf("  %-30s %6.1f%% %6.1f%% | %6.1f%% %6.1f%% %6.1f%% %6.1f%%  (plants)\n",
                name.c_str(), s.leaf.pct(), s.plant_log.pct(), s.healthy_plant_log.pct(),
                sev(s.plant_sev_log, "mild (<0.25)"), sev(s.plant_sev_log, "moderate"),
                sev(s.plant_sev_log, "strong (>=0.6)"));
    std::printf("  %-30s %7s %7s | %6.1f%% %6.1f%% %6.1f%% %6.1f%%  (images)\n", "", "", "",
                s.healthy_leaf.pct(), sev(s.leaf_sev, "mild (<0.25)"), sev(s.leaf_sev, "moderate"),
                sev(s.leaf_sev, "strong (>=0.6)"));
  }
}

/// The thesis's setting with windows of `side_px`: one centre window, raw grey, GLCM averaged
/// over the angles at distance 1, the uncut leaf mask, no colour or whole-leaf features.
core::DiagnosisParams thesisParams(int side_px) {
  core::DiagnosisParams p;
  p.windows.side_px = side_px;
  p.windows.layout = core::WindowLayout::Centre;
  p.normalise_brightness = false;
  p.colour_channel = core::ColourChannel::None;
  p.leaf_colour_anomaly = false;
  p.per_angle_features = false;
  p.glcm.distances = {1};
  p.segmentation.split_at_edges = false;
  p.combine_windows = core::PosteriorCombination::MeanProbability;  // one window: no effect
  return p;
}

/// The grey-only features against grey + each colour channel (with its mean and standard
/// deviation, and for each channel also without them), `base` otherwise; then a table.
void compareColourChannels(const char* render, const std::vector<Shot>& shots,
                           const core::DiagnosisParams& base, int plants) {
  std::vector<std::pair<std::string, Summary>> rows;
  core::DiagnosisParams p = base;
  p.colour_channel = core::ColourChannel::None;
  char label[160];
  std::snprintf(label, sizeof label, "%s, grey only%s", render,
                base.colour_channel == core::ColourChannel::None ? " (= the defaults)" : "");
  rows.emplace_back("grey only", evaluate(label, shots, p, plants));
  for (const auto channel : core::colourChannels()) {
    for (const bool stats : {true, false}) {
      p.colour_channel = channel;
      p.colour_statistics = stats;
      const std::string name =
          std::string("grey + ") + core::colourChannelName(channel) + (stats ? " + mean/std" : "");
      std::snprintf(label, sizeof label, "%s, %s%s", render, name.c_str(),
                    channel == base.colour_channel && stats == base.colour_statistics
                        ? " (= the defaults)"
                        : "");
      rows.emplace_back(name, evaluate(label, shots, p, plants));
    }
  }
  printTable((std::string(render) + ": colour channels").c_str(), rows);
}

void benchGlcm() {
  // 512 x 512 window, 32 levels, distance 1, 4 angles: the benchmark setting.
  const int n = 512, levels = 32;
  devices::sim::SeededRandom rng(5);
  core::Image8 img = core::Image8::zeros(n, n, 1);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double v = 0.5 + 0.3 * std::sin(y * 0.7) + rng.normal(0, 0.12);
      img.at(x, y) =
          static_cast<std::uint8_t>(std::clamp(static_cast<int>(v * levels), 0, levels - 1));
    }
  }
  core::GlcmParams p;
  p.levels = levels;
  const int reps = 50;
  double sink = 0;
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r) {
    auto g = core::computeGlcm(img, p);
    sink += core::textureDescriptor(*g).values[2];
  }
  const double ours = msSince(t0) / reps;
  std::printf(
      "GLCM + 13 Haralick features, 512 x 512, 32 levels, 4 angles: %.2f ms per window (target <= "
      "2 ms)%s\n",
      ours, sink > 0 ? "" : " ");
  // The floor of one counting pass on this machine: one increment per pixel into an
  // L1-resident 8-bit table, codes precomputed (computeGlcm makes two such passes).
  std::vector<std::uint16_t> codes(static_cast<std::size_t>(n) * n);
  for (auto& c : codes) c = static_cast<std::uint16_t>(rng.uniform(0, 33 * 33 * 33 - 1));
  std::vector<std::uint8_t> table(33 * 33 * 33);
  const auto t1 = Clock::now();
  for (int r = 0; r < reps; ++r) {
    for (const std::uint16_t c : codes) ++table[c];
  }
  std::printf("  a bare histogram of %zu codes into a 33^3-byte table: %.3f ms (%d)\n",
              codes.size(), msSince(t1) / reps, table[7]);
  if (!testing::skimageAvailable()) {
    std::printf("  scikit-image not installed (apt-get install python3-skimage): no ratio\n");
    return;
  }
  testing::TempDir dir("bench_glcm");
  std::string error;
  auto ref = testing::runSkimageReference(dir.path(), img, p, error, 20, false);
  if (!ref || !ref->contains("seconds_per_call")) {
    std::printf("  scikit-image run failed: %s\n", error.c_str());
    return;
  }
  const double sk = (*ref)["seconds_per_call"].get<double>() * 1000.0;
  std::printf(
      "  scikit-image %s graycomatrix + 6 graycoprops on the same input: %.2f ms -> ours is %.1fx "
      "faster "
      "(target >= 10x)\n",
      (*ref)["skimage_version"].get<std::string>().c_str(), sk, sk / ours);
}

void benchFlat(int plants, int leaves, int days, std::uint64_t seed) {
  std::printf("\n######## flat 2D leaf renderer (renderSimLeaf) ########\n");
  // The flat renderer's blades are 30-60 mm wide: the 96 px (20 mm) windows that were the
  // default before the 3D renders fit them; kept here so these figures compare with earlier runs.
  constexpr int kFlatWindowPx = 96;
  // Plants: even index trains, odd tests. Infected severities uniform in [0.05, 1]; half of
  // the infected plants show symptoms only on the base-side 25-60 % of the view.
  devices::sim::SeededRandom rng(seed);
  std::vector<Shot> shots;
  const auto t0 = Clock::now();
  devices::SimDslr dslr;
  for (int i = 0; i < 2 * plants; ++i) {
    const bool infected = i >= plants;
    const int plant = i;
    const double severity = infected ? rng.uniform(0.05, 1.0) : 0.0;
    const bool base_only = infected && rng.uniform(0, 1) < 0.5;
    for (int l = 0; l < leaves; ++l) {
      devices::SimLeafAppearance a;
      a.seed = seed * 1000003 + static_cast<std::uint64_t>(i) * 101 + l;
      a.infected = infected;
      // Leaves of one plant differ a little in severity; the base-only extent is per leaf.
      a.severity = infected ? std::clamp(severity * rng.uniform(0.8, 1.2), 0.0, 1.0) : 0.0;
      a.extent = base_only ? rng.uniform(0.25, 0.6) : 1.0;
      dslr.setLeaf(a);
      for (int d = 0; d < days; ++d) {
        auto img = dslr.capture();
        shots.push_back({plant, infected, severity, base_only, std::move(img->rgb)});
      }
    }
  }
  std::printf(
      "rendered %zu simulated leaf images (%d plants x %d leaves x %d days, %dx%d px) in %.1f s\n",
      shots.size(), 2 * plants, leaves, days, shots.front().rgb.width, shots.front().rgb.height,
      msSince(t0) / 1000);
  int whole = 0, base = 0;
  for (std::size_t i = 0; i < shots.size(); i += static_cast<std::size_t>(leaves * days)) {
    if (shots[i].infected) (shots[i].base_only ? base : whole)++;
  }
  std::printf("infected plants: %d with symptoms over the whole view, %d near the base only\n",
              whole, base);
  std::printf("thesis (single centre window, Gaussian naive Bayes, 3 days averaged): 87.8 %%\n");

  // The thesis's setting first, then one change at a time towards phenoarm's defaults.
  const core::DiagnosisParams thesis = thesisParams(kFlatWindowPx);
  evaluate("single centre window, raw grey, angle-averaged, d = 1 (thesis)", shots, thesis, plants);
  core::DiagnosisParams p = thesis;
  p.normalise_brightness = true;
  evaluate("single centre window, brightness-normalised", shots, p, plants);
  p = thesis;
  p.windows.layout = core::WindowLayout::AlongLeaf;
  evaluate("5 windows along the leaf, windows by mean probability, raw grey", shots, p, plants);
  p.combine_windows = core::PosteriorCombination::MeanLogProbability;
  evaluate("5 windows along the leaf, windows by mean log probability, raw grey", shots, p, plants);
  p.normalise_brightness = true;
  evaluate("  + brightness-normalised", shots, p, plants);
  p.per_angle_features = true;
  evaluate("  + per-angle features", shots, p, plants);
  p.glcm.distances = {1, 3};
  evaluate(
      "  + distances 1 and 3 (= phenoarm's former defaults but the window side and colour "
      "channel)",
      shots, p, plants);
  core::DiagnosisParams flat_defaults;
  flat_defaults.windows.side_px = kFlatWindowPx;
  compareColourChannels("flat", shots, flat_defaults, plants);
}

/// The whole-leaf features, the edge split and angle-averaged GLCM, one change at a time from
/// the former defaults (grey + hue per-angle GLCM windows only) to the current ones.
void compareLeafFeatures(const std::vector<Shot>& shots, int plants) {
  std::vector<std::pair<std::string, core::DiagnosisParams>> steps;
  core::DiagnosisParams p;
  p.leaf_colour_anomaly = false;
  p.segmentation.split_at_edges = false;
  p.per_angle_features = true;
  steps.emplace_back("former defaults (windows only)", p);
  p.leaf_colour_anomaly = true;
  steps.emplace_back("+ leaf colour anomaly", p);
  p.segmentation.split_at_edges = true;
  steps.emplace_back("+ split at edges", p);
  p.per_angle_features = false;
  steps.emplace_back("+ angle-mean GLCM (= defaults)", p);
  p.windows.count = 9;
  steps.emplace_back("defaults, 9 windows", p);
  std::vector<std::pair<std::string, Summary>> rows;
  for (const auto& [name, params] : steps)
    rows.emplace_back(name, evaluate(("3d, " + name).c_str(), shots, params, plants));
  printTable("3d: whole-leaf features", rows);
}

int bench3d(int plants, int leaves, int days, std::uint64_t seed, bool quick) {
  std::printf("\n######## 3D: simulated plants seen by the station's DSLR ########\n");
  if (leaves > devices::kFewestSimPlantLeaves) {
    std::fprintf(stderr, "3d: at most %d leaves per plant\n", devices::kFewestSimPlantLeaves);
    return 2;
  }
  // Plant i: simulated plant seed (seed + 1) * 100000 + 50000 + i (no overlap with
  // simulate-leaves' (seed + 1) * 100000 + i for fewer than 50000 plants). The infected ones'
  // severities are spread evenly over [0.05, 1] (simulate-leaves' default range; the
  // station's plants have 0.3..1), so that training (even) and test (odd) plants both cover
  // mild to strong whatever the count; each leaf x0.8..1.2; symptoms over the whole blade.
  std::vector<Shot> shots;
  int hidden = 0;  // shots whose optical axis meets another leaf than the aimed one
  const auto t0 = Clock::now();
  for (int i = 0; i < 2 * plants; ++i) {
    const bool infected = i >= plants;
    const double severity = infected ? 0.05 + 0.95 * (i - plants + 0.5) / plants : 0.0;
    // PHENOARM_BENCH_CACHE=DIR keeps the renders as PNG (lossless: the same pixels) for
    // repeated runs while comparing settings.
    const char* cache = std::getenv("PHENOARM_BENCH_CACHE");
    const std::filesystem::path cache_dir =
        cache ? std::filesystem::path(cache) /
                    ("3d_s" + std::to_string(seed) + "_n" + std::to_string(plants) + "_l" +
                     std::to_string(leaves) + "_d" + std::to_string(days))
              : std::filesystem::path();
    const auto cached = [&](int k) {
      return cache_dir / ("p" + std::to_string(i) + "_" + std::to_string(k) + ".png");
    };
    if (cache && std::filesystem::exists(cached(leaves * days - 1))) {
      for (int k = 0; k < leaves * days; ++k) {
        auto img = core::readImage(cached(k));
        if (!img) {
          std::fprintf(stderr, "3d: cache: %s\n", img.error().message.c_str());
          return 1;
        }
        shots.push_back({i, infected, severity, false, std::move(img.value())});
      }
      continue;
    }
    auto leaf_shots = devices::simulatePlantLeafShots(
        (seed + 1) * 100000 + 50000 + static_cast<std::uint64_t>(i), infected, severity,
        seed * 1000003 + static_cast<std::uint64_t>(i) * 101, leaves, days);
    if (!leaf_shots) {
      std::fprintf(stderr, "3d: plant %d: %s\n", i, leaf_shots.error().message.c_str());
      return 1;
    }
    if (cache) {
      std::filesystem::create_directories(cache_dir);
      int k = 0;
      for (const auto& ls : *leaf_shots) (void)core::writeImage(cached(k++), ls.rgb);
    }
    for (auto& ls : *leaf_shots) {
      hidden += ls.leaf_in_view != ls.leaf_index;
      shots.push_back({i, infected, severity, false, std::move(ls.rgb)});
    }
  }
  std::printf(
      "rendered %zu leaf images (%d plants x %d top leaves x %d days, %dx%d px) in %.1f s\n",
      shots.size(), 2 * plants, leaves, days, shots.front().rgb.width, shots.front().rgb.height,
      msSince(t0) / 1000);
  std::printf("  %d of %zu shots show another leaf than the aimed one on the optical axis\n",
              hidden, shots.size());
  std::printf("thesis (single centre window, Gaussian naive Bayes, 3 days averaged): 87.8 %%\n");
  compareLeafFeatures(shots, plants);
  if (quick) return 0;
  const core::DiagnosisParams defaults;
  compareColourChannels("3d", shots, defaults, plants);
  // The window side (and, for the smaller ones, more windows along the leaf): the 3D leaves
  // are 7-40 mm wide and look narrower where folded or seen obliquely.
  const std::pair<int, int> choices[] = {{32, 5}, {48, 5}, {64, 5}, {96, 5}, {32, 9}, {48, 9}};
  for (const auto& [side, count] : choices) {
    // Grey only, as when the side was chosen (TextureWindowParams::side_px's figures).
    core::DiagnosisParams p = defaults;
    p.colour_channel = core::ColourChannel::None;
    p.windows.side_px = side;
    p.windows.count = count;
    char label[160];
    std::snprintf(label, sizeof label,
                  "3d, grey only, %d px windows (%.1f mm), %d along the leaf%s", side, side * 0.21,
                  count,
                  side == defaults.windows.side_px && count == defaults.windows.count
                      ? " (= the default side)"
                      : "");
    evaluate(label, shots, p, plants);
  }
  const core::DiagnosisParams thesis = thesisParams(defaults.windows.side_px);
  evaluate(
      "3d, single centre window of the default side, raw grey, angle-averaged, d = 1 "
      "(thesis)",
      shots, thesis, plants);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int plants = argc > 1 ? std::atoi(argv[1]) : 24;
  const int leaves = argc > 2 ? std::atoi(argv[2]) : 2;
  const int days = argc > 3 ? std::atoi(argv[3]) : 3;
  const std::uint64_t seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 1;
  const std::string renders = argc > 5 ? argv[5] : "flat,3d";
  if (plants < 2 || leaves < 1 || days < 1 ||
      (renders.find("flat") == std::string::npos && renders.find("3d") == std::string::npos)) {
    std::fprintf(stderr,
                 "usage: bench-diagnosis [plants_per_class>=2] [leaves>=1] [days>=1] [seed] "
                 "[renders: flat,3d,3d-quick]\n");
    return 2;
  }
  benchGlcm();
  if (renders.find("flat") != std::string::npos) benchFlat(plants, leaves, days, seed);
  if (renders.find("3d") != std::string::npos)
    return bench3d(plants, leaves, days, seed, renders.find("quick") != std::string::npos);
  return 0;
}
