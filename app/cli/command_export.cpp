// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>
#include <sstream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/session_dirs.h"
#include "core/file_io.h"
#include "core/trait_table.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli export --csv OUT.csv SESSION_DIR...\n"
    "  Writes the tidy trait table of processed sessions: one row per plant and one per\n"
    "  leaf, units in the column names, unmeasured traits empty.\n";

}  // namespace

int runExportCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "export", kUsage, {"csv"}, {}, exit_code);
  if (!args) return exit_code;
  auto out = args->value("csv");
  auto sessions = expandSessionDirs(args->positional());
  if (!out || !sessions || sessions->empty()) {
    std::cerr << "phenoarm-cli export: "
              << (!out ? "--csv OUT.csv is required" : !sessions ? sessions.error().message : "no session given")
              << "\n" << kUsage;
    return 2;
  }
  std::vector<std::vector<std::string>> rows;
  int skipped = 0;
  for (const auto& dir : *sessions) {
    auto manifest = core::readSessionManifest(dir);
    auto traits = manifest ? core::readTraits(dir) : core::Result<core::TraitsDocument>(manifest.error());
    if (!traits) {
      ++skipped;
      std::cerr << "phenoarm-cli export: skipped " << dir.string() << ": " << traits.error().message
                << (traits.error().code == core::ErrorCode::NotFound ? " (run 'phenoarm-cli process' first)" : "")
                << "\n";
      continue;
    }
    for (auto& row : core::traitTableRows(*manifest, *traits)) rows.push_back(std::move(row));
  }
  std::ostringstream csv;
  core::writeCsv(csv, core::traitTableColumns(), rows);
  if (auto st = core::writeFileAtomically(*out, csv.str()); !st) {
    std::cerr << "phenoarm-cli export: " << st.error().message << "\n";
    return 1;
  }
  std::cout << "wrote " << rows.size() << " rows from " << sessions->size() - skipped << " sessions to " << *out
            << "\n";
  return skipped == 0 ? 0 : 1;
}

}  // namespace phenoarm::app
