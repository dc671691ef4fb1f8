// SPDX-License-Identifier: GPL-3.0-or-later
// Accuracy and speed of the 3D pipeline on simulated plants with known truth.
//
// usage: bench-pipeline [--plants N] [--seed S] [--repeats R] [--open3d 0|1] [--open3d-dir DIR]
//                       [--open3d-input raw|filtered] [--views N]
// Simulates N plants across V2..V5 (default 64), runs the pipeline with both segmentation
// methods and prints the accuracy table against truth and the per-stage timing (median
// over plants of the fastest of R runs, one thread). Then (unless --open3d 0) it writes
// the same raw views with their poses to a temporary folder and times the same filtering
// and clustering steps with Open3D (bench/open3d_thesis.py, Debian's python3-open3d, one
// OpenMP thread), printing its stage medians next to the thesis method's and the ratio.
// --open3d-dir keeps the Open3D inputs in DIR instead of a removed temporary folder.
// --open3d-input filtered gives Open3D the views after our flying-pixel filter (a step its
// version lacks), so that both filter and cluster the same points; raw (default) gives it
// the views as recorded.
// --views N simulates N views spread over the default arc's 70 degrees instead of its 5: 3 is
// the thesis's plan, for which the speed target is set.
// The interpreter is $PHENOARM_PYTHON, else /usr/bin/python3 (Debian's, which has the
// package; a python3 earlier on PATH may be another one), else python3.
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/freed_memory_reuse.h"
#include "core/pcd_io.h"
#include "bench/simulated_plant.h"
#include "core/pipeline.h"
#include "core/trait_evaluation.h"
#include "core/truth.h"
#include "devices/acquisition/view_planner.h"
#include "devices/sim/session_simulator.h"

namespace {

using namespace phenoarm;
namespace fs = std::filesystem;

struct Options {
  int plants = 64;
  int seed = 1000;
  int repeats = 3;
  bool open3d = true;
  std::string open3d_dir;  ///< empty: a temporary folder, removed afterwards
  bool open3d_filtered = false;
  int views = 0;  ///< 0: the default arc's
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--plants")) o.plants = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) o.seed = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeats")) o.repeats = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--open3d")) o.open3d = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--open3d-dir")) o.open3d_dir = argv[i + 1];
    if (!std::strcmp(argv[i], "--open3d-input"))
      o.open3d_filtered = !std::strcmp(argv[i + 1], "filtered");
    if (!std::strcmp(argv[i], "--views")) o.views = std::atoi(argv[i + 1]);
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

/// The stages both implementations have; ours also removes flying pixels per view before
/// merging and measures traits after segmenting, which Open3D's version does not do.
const std::vector<std::string> kSharedStages = {"merge", "crop", "statistical_outliers",
                                                "segmentation"};

double sharedTotal(const std::map<std::string, double>& stages) {
  double t = 0;
  for (const std::string& s : kSharedStages) t += stages.count(s) ? stages.at(s) : 0.0;
  return t;
}

std::string pythonInterpreter() {
  if (const char* p = std::getenv("PHENOARM_PYTHON"); p && *p) return p;
  std::error_code ec;
  return fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
}

/// Writes, per session, the raw views (camera frame, as recorded) and plant.json with
/// T_base_tof per view and the working volume box: the input of bench/open3d_thesis.py.
/// With `filtered`, the views after our flying-pixel filter (default parameters).
bool writeOpen3dInputs(const std::vector<core::LoadedSession>& sessions, const fs::path& dir,
                       bool filtered) {
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    const core::LoadedSession& s = sessions[i];
    char name[32];
    std::snprintf(name, sizeof name, "plant_%03zu", i);
    const fs::path folder = dir / name;
    nlohmann::json meta;
    meta["session"] = s.manifest.id;
    meta["T_base_tof"] = nlohmann::json::array();
    for (std::size_t v = 0; v < s.views.size(); ++v) {
      const core::Cloud view =
          filtered
              ? core::removeFlyingPixels(s.views[v], core::PipelineParams{}.flying_pixels).cloud
              : s.views[v];
      if (auto st = core::writeViewPcd(folder / ("view_" + std::to_string(v) + ".pcd"), view);
          !st) {
        std::fprintf(stderr, "open3d comparison: %s\n", st.error().message.c_str());
        return false;
      }
      const Eigen::Matrix4d T =
          (s.manifest.views[v].T_base_flange * s.manifest.calibration.T_flange_tof).matrix();
      nlohmann::json rows = nlohmann::json::array();
      for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
      meta["T_base_tof"].push_back(rows);
    }
    const Eigen::Vector3d& lo = s.manifest.workspace.crop_min_base;
    const Eigen::Vector3d& hi = s.manifest.workspace.crop_max_base;
    meta["crop_min"] = {lo.x(), lo.y(), lo.z()};
    meta["crop_max"] = {hi.x(), hi.y(), hi.z()};
    std::ofstream(folder / "plant.json") << meta.dump();
  }
  return true;
}

/// Runs a command and returns its standard output, or nullopt when it could not start or
/// exited non-zero.
std::optional<std::string> runCapture(const std::string& command, int& exit_code) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  exit_code = ::pclose(pipe);
  return out;
}

/// The Open3D comparison (see the file comment). `ours` holds the thesis method's stage
/// times per plant (of its fastest run), `our_leaves` its leaf counts.
void compareWithOpen3d(const std::vector<core::LoadedSession>& sessions,
                       const std::vector<std::map<std::string, double>>& ours,
                       const std::vector<int>& our_leaves, const std::vector<std::size_t>& our_kept,
                       const Options& opt) {
  std::printf("Open3D comparison (thesis method, the same simulated views, one thread):\n");
  const std::string python = pythonInterpreter();
  const fs::path script = fs::path(PHENOARM_SOURCE_DIR) / "bench" / "open3d_thesis.py";
  std::error_code ec;
  if (!fs::exists(script, ec)) {
    std::printf("  skipped: %s not found\n", script.string().c_str());
    return;
  }
  if (std::system((python + " -c 'import open3d' >/dev/null 2>&1").c_str()) != 0) {
    std::printf(
        "  skipped: %s cannot import open3d; install it with apt-get install python3-open3d (or "
        "set "
        "PHENOARM_PYTHON to an interpreter that has it)\n",
        python.c_str());
    return;
  }
  const bool keep = !opt.open3d_dir.empty();
  const fs::path dir =
      keep ? fs::path(opt.open3d_dir)
           : fs::temp_directory_path() / ("phenoarm_bench_open3d_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  if (!writeOpen3dInputs(sessions, dir, opt.open3d_filtered)) {
    if (!keep) fs::remove_all(dir, ec);
    return;
  }
  int code = 0;
  const auto out =
      runCapture("OMP_NUM_THREADS=1 " + python + " " + script.string() + " --repeats " +
                     std::to_string(std::max(1, opt.repeats)) + " " + dir.string(),
                 code);
  if (!keep) fs::remove_all(dir, ec);
  nlohmann::json result;
  try {
    if (!out) throw std::runtime_error("could not start " + python);
    result = nlohmann::json::parse(*out);
  } catch (const std::exception& e) {
    std::printf("  failed: %s (exit %d): %s\n", script.string().c_str(), code, e.what());
    return;
  }
  if (code != 0 || result.contains("error") || !result.contains("plants") ||
      result["plants"].size() != sessions.size()) {
    std::printf("  failed: %s (exit %d) said: %s\n", script.string().c_str(), code,
                result.value("error", std::string("unexpected output")).c_str());
    return;
  }
  std::printf(
      "  Open3D %s, OMP_NUM_THREADS=%s, fastest of %d runs per plant, input: %s views; ratio = "
      "Open3D / ours\n",
      result.value("open3d_version", std::string("?")).c_str(),
      result.value("threads", std::string("?")).c_str(), std::max(1, opt.repeats),
      opt.open3d_filtered ? "flying-pixel filtered" : "raw");
  std::printf("  %-28s %8s %9s %6s %6s %7s %7s %7s %8s\n", "session", "ours_ms", "open3d_ms",
              "ratio", "leaves", "o3d_lvs", "points", "o3d_pts", "ours_all");
  std::map<std::string, std::vector<double>> o3d_stage, our_stage;
  std::vector<double> ratios;
  int same_leaves = 0;
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    const nlohmann::json& p = result["plants"][i];
    std::map<std::string, double> theirs;
    for (const auto& [k, v] : p["stages_ms"].items()) theirs[k] = v.get<double>();
    const double a = sharedTotal(ours[i]), b = sharedTotal(theirs);
    for (const std::string& st : kSharedStages) {
      o3d_stage[st].push_back(theirs[st]);
      our_stage[st].push_back(ours[i].count(st) ? ours[i].at(st) : 0.0);
    }
    o3d_stage["shared"].push_back(b);
    our_stage["shared"].push_back(a);
    ratios.push_back(b / std::max(a, 1e-9));
    const int lv = p.value("leaves", -1);
    same_leaves += lv == our_leaves[i];
    std::printf("  %-28s %8.2f %9.2f %6.2f %6d %7d %7zu %7d %8.2f\n",
                sessions[i].manifest.id.c_str(), a, b, b / std::max(a, 1e-9), our_leaves[i], lv,
                our_kept[i], p.value("points_kept", -1), ours[i].at("total"));
  }
  std::printf(
      "  (ours_ms and open3d_ms: merge + crop + statistical_outliers + segmentation; points: kept "
      "after the "
      "outlier filter; ours_all: our whole pipeline with flying pixels and traits)\n");
  std::printf("  median per stage (ms):   %-22s %9s %9s %7s\n", "stage", "ours", "open3d", "ratio");
  for (const char* st : {"merge", "crop", "statistical_outliers", "segmentation", "shared"}) {
    const double a = median(our_stage[st]), b = median(o3d_stage[st]);
    std::printf("                           %-22s %9.2f %9.2f %7.2f\n", st, a, b,
                b / std::max(a, 1e-9));
  }
  std::vector<double> ours_all;
  for (const auto& m : ours) ours_all.push_back(m.at("total"));
  std::printf(
      "  median ratio over plants %.2f; our whole pipeline median %.2f ms; same leaf count in %d "
      "of %zu "
      "plants (they differ where the inputs or the two crops differ)\n\n",
      median(ratios), median(ours_all), same_leaves, sessions.size());
}

}  // namespace

int main(int argc, char** argv) {
  phenoarm::core::keepFreedMemoryForReuse();  // as phenoarm and phenoarm-cli do
  const Options opt = parseOptions(argc, argv);
  const fs::path dir =
      fs::temp_directory_path() / ("phenoarm_bench_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(dir);

  std::vector<core::LoadedSession> sessions;
  std::vector<core::PlantTruth> truths;
  core::NullProgress quiet;
  devices::sim::SimulatedSessionParams sim;
  if (opt.views > 0) sim.views.azimuths_deg = devices::spreadAzimuths(opt.views);
  for (int i = 0; i < opt.plants; ++i) {
    auto plant = bench::simulatePlant(sim, static_cast<std::uint64_t>(opt.seed + i), dir);
    if (!plant) {
      std::fprintf(stderr, "simulation failed: %s\n", plant.error().message.c_str());
      return 1;
    }
    sessions.push_back(std::move(plant->session));
    truths.push_back(std::move(plant->truth));
  }
  fs::remove_all(dir);

  std::size_t raw_points = 0;
  for (const auto& s : sessions) {
    for (const auto& v : s.views) raw_points += v.size();
  }
  std::printf(
      "phenoarm pipeline benchmark: %d simulated plants (V2..V5, seeds %d..%d), %zu views, %zu raw "
      "pixels per plant\n\n",
      opt.plants, opt.seed, opt.seed + opt.plants - 1, sim.views.azimuths_deg.size(),
      raw_points / sessions.size());

  const std::vector<std::pair<const char*, core::SegmentationMethod>> methods = {
      {"thesis", core::SegmentationMethod::Thesis}, {"robust", core::SegmentationMethod::Robust}};
  std::vector<std::map<std::string, double>> thesis_stages;
  std::vector<int> thesis_leaves;
  std::vector<std::size_t> thesis_kept;
  for (const auto& [name, method] : methods) {
    core::PipelineParams params;
    params.segmentation.method = method;
    MethodRun run;
    const bool keep_for_open3d = method == core::SegmentationMethod::Thesis;
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      std::map<std::string, double> best;
      core::TraitsDocument doc;
      for (int r = 0; r < std::max(1, opt.repeats); ++r) {
        auto out = core::runPipeline(sessions[i], params, quiet);
        if (!out) return 1;
        if (r == 0 || out->traits.timing_ms.at("total") < best.at("total"))
          best = out->traits.timing_ms;
        doc = std::move(out->traits);
      }
      for (const auto& [stage, ms] : best) run.stage_ms[stage].push_back(ms);
      if (keep_for_open3d) {
        thesis_stages.push_back(best);
        thesis_leaves.push_back(doc.traits.leaf_count);
        thesis_kept.push_back(doc.points_kept);
      }
      core::PlantEvaluation e = core::evaluatePlant(doc.traits, truths[i]);
      e.session = sessions[i].manifest.id;
      run.evaluations.push_back(std::move(e));
    }
    std::printf("%s\n", core::formatAccuracyReport(core::aggregate(run.evaluations),
                                                   std::string("segmentation method: ") + name)
                            .c_str());
    std::printf("  timing, median over plants of the best of %d runs (ms):", opt.repeats);
    for (const auto& [stage, values] : run.stage_ms)
      std::printf("  %s %.2f", stage.c_str(), median(values));
    std::printf("\n  slowest plant total: %.2f ms\n\n",
                *std::max_element(run.stage_ms["total"].begin(), run.stage_ms["total"].end()));
  }
  if (opt.open3d) compareWithOpen3d(sessions, thesis_stages, thesis_leaves, thesis_kept, opt);
  std::printf(
      "reference (thesis, real plants): leaf length median 11.1 %% (mean 13.1 %%), stem height "
      "median 12.5 %% "
      "(mean 13.7 %%)\n");
  return 0;
}
