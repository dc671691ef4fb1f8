// SPDX-License-Identifier: GPL-3.0-or-later
#include <chrono>
#include <ctime>
#include <iostream>

#include <unistd.h>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "core/utc_time.h"
#include "devices/sim/session_simulator.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli simulate --out DIR [--count N] [--seed S] [--stage V2|V3|V4|V5]\n"
    "  Writes N simulated scan sessions (3 ToF views each, with ground truth) under DIR.\n"
    "  --count N   number of plants (default 3)\n"
    "  --seed S    seed of the first plant; plant i uses S + i (default 1)\n"
    "  --stage V   growth stage of every plant (default: drawn per plant from V2..V5)\n";

/// Prints per-stage progress on one line of the terminal; silent when stderr is not one.
class ConsoleProgress final : public core::Progress {
 public:
  explicit ConsoleProgress(std::string prefix) : prefix_(std::move(prefix)) {}
  void report(double fraction, std::string_view stage) override {
    if (!interactive_) return;
    std::cerr << "\r" << prefix_ << " " << static_cast<int>(fraction * 100) << "% " << stage << "\033[K"
              << std::flush;
  }
  void finish() const {
    if (interactive_) std::cerr << "\r\033[K" << std::flush;
  }
  bool cancelled() const override { return false; }

 private:
  std::string prefix_;
  bool interactive_ = ::isatty(STDERR_FILENO) != 0;
};

}  // namespace

int runSimulateCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "simulate", kUsage, {"out", "count", "seed", "stage", "created"}, {}, exit_code);
  if (!args) return exit_code;
  auto out = args->value("out");
  auto count = args->integer("count", 3, 1, 100000);
  auto seed = args->integer("seed", 1, 0, (1LL << 62));
  if (!out || !count || !seed) {
    std::cerr << "phenoarm-cli simulate: "
              << (!out ? std::string("--out DIR is required") : !count ? count.error().message : seed.error().message)
              << "\n" << kUsage;
    return 2;
  }
  std::optional<devices::sim::GrowthStage> fixed_stage;
  if (auto text = args->value("stage")) {
    auto stage = devices::sim::parseGrowthStage(*text);
    if (!stage) {
      std::cerr << "phenoarm-cli simulate: " << stage.error().message << "\n";
      return 2;
    }
    fixed_stage = *stage;
  }
  // --created fixes the timestamp (and so the session ids) for reproducible output.
  const std::string created = args->value("created").value_or(core::utcNow());

  int failures = 0;
  for (long long i = 0; i < *count; ++i) {
    const auto plant_seed = static_cast<std::uint64_t>(*seed + i);
    devices::sim::SimulatedSessionParams params;
    params.plant.stage = fixed_stage.value_or(devices::sim::growthStageForSeed(plant_seed));
    ConsoleProgress progress("plant " + std::to_string(i + 1) + "/" + std::to_string(*count));
    auto dir = devices::sim::simulateSession(params, plant_seed, *out, created, progress);
    progress.finish();
    if (dir) {
      std::cout << dir->string() << "\n";
    } else {
      ++failures;
      std::cerr << "phenoarm-cli simulate: plant seed " << plant_seed << ": " << dir.error().message << "\n";
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace phenoarm::app
