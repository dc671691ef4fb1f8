// SPDX-License-Identifier: GPL-3.0-or-later
#include <atomic>
#include <iostream>
#include <mutex>
#include <thread>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/session_dirs.h"
#include "core/pipeline.h"
#include "core/trait_store.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli process [--jobs J] [--method thesis|robust] [--db FILE|URI] SESSION_DIR...\n"
    "  Runs the 3D pipeline on each session and writes its results/ (traits.json,\n"
    "  segmented.pcd). A folder of sessions stands for every session in it.\n"
    "  --jobs J     sessions processed in parallel (default 1)\n"
    "  --method M   stem/leaf segmentation: robust (default) or thesis\n"
    "  --db FILE|URI also record each processed session in this trait database, an SQLite file or a\n"
    "               postgresql:// server (see 'db')\n";

}  // namespace

int runProcessCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "process", kUsage, {"jobs", "method", "db"}, {}, exit_code);
  if (!args) return exit_code;
  auto jobs = args->integer("jobs", 1, 1, 256);
  if (!jobs) {
    std::cerr << "phenoarm-cli process: " << jobs.error().message << "\n";
    return 2;
  }
  core::PipelineParams params;
  const std::string method = args->value("method").value_or("robust");
  if (method == "thesis") {
    params.segmentation.method = core::SegmentationMethod::Thesis;
  } else if (method != "robust") {
    std::cerr << "phenoarm-cli process: --method must be thesis or robust, got '" << method << "'\n";
    return 2;
  }
  auto sessions = expandSessionDirs(args->positional());
  if (!sessions || sessions->empty()) {
    std::cerr << "phenoarm-cli process: " << (sessions ? "no session given" : sessions.error().message) << "\n"
              << kUsage;
    return 2;
  }

  // Opened before the work, so a bad database file fails at once rather than after it.
  std::optional<core::TraitStore> store;
  if (auto db = args->value("db")) {
    auto opened = core::TraitStore::open(*db);
    if (!opened) {
      std::cerr << "phenoarm-cli process: " << opened.error().message << "\n";
      return 1;
    }
    store = std::move(*opened);
  }

  // Workers take the next session from a shared counter. What follows a finished session
  // (its output line and, with --db, its database write) happens under one mutex: the pipeline
  // runs in parallel, the one TraitStore is used by one thread at a time (an SQLite
  // connection may move between threads, never be used by two at once) and the database is
  // updated in this same run, one transaction per session, as each finishes.
  std::atomic<std::size_t> next{0};
  std::atomic<int> failures{0};
  std::size_t done = 0;
  std::mutex finish;  // output lines and database writes
  auto worker = [&] {
    core::NullProgress progress;
    for (std::size_t i = next++; i < sessions->size(); i = next++) {
      const auto& dir = (*sessions)[i];
      auto result = core::processSession(dir, params, progress);
      std::lock_guard<std::mutex> lock(finish);
      ++done;
      // Recorded from the files just written, as 'db import' would.
      auto recorded = result && store ? store->importSession(dir)
                                      : core::Result<core::ImportOutcome>(core::ImportOutcome::Added);
      if (result && !recorded) {
        ++failures;
        std::cerr << "[" << done << "/" << sessions->size() << "] " << dir.string()
                  << ": processed but not recorded: " << recorded.error().message << "\n";
      } else if (result) {
        std::cout << "[" << done << "/" << sessions->size() << "] " << dir.string() << ": "
                  << result->traits.leaf_count << " leaves, " << result->traits.warnings.size() << " warnings, "
                  << result->timing_ms.at("total") << " ms\n";
      } else {
        ++failures;
        std::cerr << "[" << done << "/" << sessions->size() << "] " << dir.string()
                  << ": FAILED: " << result.error().message << "\n";
      }
    }
  };
  std::vector<std::thread> threads;
  const auto thread_count = std::min<std::size_t>(static_cast<std::size_t>(*jobs), sessions->size());
  for (std::size_t t = 0; t < thread_count; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (failures > 0) {
    std::cerr << "phenoarm-cli process: " << failures << " of " << sessions->size() << " sessions failed\n";
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace phenoarm::app
