// SPDX-License-Identifier: GPL-3.0-or-later
// Accuracy and speed of the 3D pipeline on simulated plants with known truth.
//
// usage: bench-pipeline [--plants N] [--seed S] [--repeats R]
// Simulates N plants across V2..V5 (default 64), runs the pipeline with both segmentation
// methods and prints the accuracy table against truth and the per-stage timing (median
// over plants of the fastest of R runs, one thread).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <unistd.h>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/pipeline.h"
#include "core/trait_evaluation.h"
#include "core/truth.h"
#include "devices/sim/session_simulator.h"

namespace {

using namespace phenoarm;
namespace fs = std::filesystem;

struct Options {
  int plants = 64;
  int seed = 1000;
  int repeats = 3;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--plants")) o.plants = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) o.seed = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeats")) o.repeats = std::atoi(argv[i + 1]);
  }
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct MethodRun {
  std::vector<core::PlantEvaluation> evaluations;
  std::map<std::string, std::vector<double>> stage_ms;  // per stage, one entry per plant
};

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parseOptions(argc, argv);
  const fs::path dir = fs::temp_directory_path() / ("phenoarm_bench_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(dir);

  std::vector<core::LoadedSession> sessions;
  std::vector<core::PlantTruth> truths;
  core::NullProgress quiet;
  for (int i = 0; i < opt.plants; ++i) {
    devices::sim::SimulatedSessionParams params;
    const auto seed = static_cast<std::uint64_t>(opt.seed + i);
    params.plant.stage = static_cast<devices::sim::GrowthStage>(2 + seed % 4);
    auto path = devices::sim::simulateSession(params, seed, dir, "2026-12-14T10:00:00Z", quiet);
    if (!path) {
      std::fprintf(stderr, "simulation failed: %s\n", path.error().message.c_str());
      return 1;
    }
    auto session = core::loadSession(*path);
    auto truth = core::readTruth(*path);
    if (!session || !truth) return 1;
    sessions.push_back(std::move(*session));
    truths.push_back(std::move(*truth));
  }
  fs::remove_all(dir);

  std::size_t raw_points = 0;
  for (const auto& s : sessions) {
    for (const auto& v : s.views) raw_points += v.size();
  }
  std::printf("phenoarm pipeline benchmark: %d simulated plants (V2..V5, seeds %d..%d), %zu raw pixels per plant\n\n",
              opt.plants, opt.seed, opt.seed + opt.plants - 1, raw_points / sessions.size());

  const std::vector<std::pair<const char*, core::SegmentationMethod>> methods = {
      {"thesis", core::SegmentationMethod::Thesis}, {"robust", core::SegmentationMethod::Robust}};
  for (const auto& [name, method] : methods) {
    core::PipelineParams params;
    params.segmentation.method = method;
    MethodRun run;
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      std::map<std::string, double> best;
      core::TraitsDocument doc;
      for (int r = 0; r < std::max(1, opt.repeats); ++r) {
        auto out = core::runPipeline(sessions[i], params, quiet);
        if (!out) return 1;
        if (r == 0 || out->traits.timing_ms.at("total") < best.at("total")) best = out->traits.timing_ms;
        doc = std::move(out->traits);
      }
      for (const auto& [stage, ms] : best) run.stage_ms[stage].push_back(ms);
      core::PlantEvaluation e = core::evaluatePlant(doc.traits, truths[i]);
      e.session = sessions[i].manifest.id;
      run.evaluations.push_back(std::move(e));
    }
    std::printf("%s\n", core::formatAccuracyReport(core::aggregate(run.evaluations),
                                                   std::string("segmentation method: ") + name)
                            .c_str());
    std::printf("  timing, median over plants of the best of %d runs (ms):", opt.repeats);
    for (const auto& [stage, values] : run.stage_ms) std::printf("  %s %.2f", stage.c_str(), median(values));
    std::printf("\n  slowest plant total: %.2f ms\n\n",
                *std::max_element(run.stage_ms["total"].begin(), run.stage_ms["total"].end()));
  }
  std::printf("reference (thesis, real plants): leaf length median 11.1 %% (mean 13.1 %%), stem height median 12.5 %% "
              "(mean 13.7 %%)\n");
  return 0;
}
