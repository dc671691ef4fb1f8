// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/session_dirs.h"
#include "core/trait_evaluation.h"
#include "core/traits_io.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli evaluate [--per-plant] SESSION_DIR...\n"
    "  Compares each processed session's results/traits.json with its truth/truth.json\n"
    "  and prints the accuracy table (leaf count, recall, length/height/area errors).\n";

}  // namespace

int runEvaluateCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "evaluate", kUsage, {}, {"per-plant"}, exit_code);
  if (!args) return exit_code;
  auto sessions = expandSessionDirs(args->positional());
  if (!sessions || sessions->empty()) {
    std::cerr << "phenoarm-cli evaluate: " << (sessions ? "no session given" : sessions.error().message) << "\n"
              << kUsage;
    return 2;
  }
  std::vector<core::PlantEvaluation> evaluations;
  int skipped = 0;
  for (const auto& dir : *sessions) {
    auto traits = core::readTraits(dir);
    auto truth = traits ? core::readTruth(dir) : core::Result<core::PlantTruth>(traits.error());
    if (!truth) {
      ++skipped;
      std::cerr << "phenoarm-cli evaluate: skipped " << dir.string() << ": " << truth.error().message << "\n";
      continue;
    }
    core::PlantEvaluation e = core::evaluatePlant(traits->traits, *truth);
    e.session = dir.filename().string();
    if (args->has("per-plant")) {
      std::cout << e.session << ": leaves " << e.measured_leaf_count << " of " << e.truth_leaf_count << ", missed "
                << e.missed_leaves << ", spurious " << e.spurious_leaves << ", stem height error "
                << (e.stem_height_error_pct ? std::to_string(*e.stem_height_error_pct) + " %" : "n/a") << "\n";
    }
    evaluations.push_back(std::move(e));
  }
  std::cout << core::formatAccuracyReport(core::aggregate(evaluations), "Accuracy against truth");
  return skipped == 0 ? 0 : 1;
}

}  // namespace phenoarm::app
