// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>
#include <set>
#include <sstream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/session_dirs.h"
#include "core/file_io.h"
#include "core/trait_store.h"
#include "core/trait_table.h"

namespace phenoarm::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli db import [--db FILE|URI] SESSION_DIR...\n"
    "       phenoarm-cli db export --csv OUT.csv [--db FILE|URI] [--batch B] [--plant ID]\n"
    "                              [--from YYYY-MM-DD] [--to YYYY-MM-DD]\n"
    "  The trait database: an SQLite file (default $XDG_DATA_HOME/phenoarm/traits.sqlite, else\n"
    "  ~/.local/share/phenoarm/traits.sqlite; the GUI uses the same one), or a database on a\n"
    "  PostgreSQL server shared by several stations, named by its URI\n"
    "  postgresql://user:password@host:port/database (the database must exist).\n"
    "  import   records processed sessions (a folder of sessions stands for every session in\n"
    "           it); a session already recorded is replaced, never duplicated\n"
    "  export   writes the tidy trait table of the selected sessions, the same columns and\n"
    "           cells as 'phenoarm-cli export'; --from/--to select by the session's creation\n"
    "           date (UTC), both ends included\n";

/// The database named by --db, else the default one (its folder created).
core::Result<fs::path> databasePath(const Args& args) {
  if (auto db = args.value("db")) return fs::path(*db);
  return core::defaultTraitDatabasePath();
}

int runImport(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "db import", kUsage, {"db"}, {}, exit_code);
  if (!args) return exit_code;
  auto sessions = expandSessionDirs(args->positional());
  if (!sessions || sessions->empty()) {
    std::cerr << "phenoarm-cli db import: "
              << (sessions ? "no session given" : sessions.error().message) << "\n"
              << kUsage;
    return 2;
  }
  auto path = databasePath(*args);
  auto store = path ? core::TraitStore::open(*path) : core::Result<core::TraitStore>(path.error());
  if (!store) {
    std::cerr << "phenoarm-cli db import: " << store.error().message << "\n";
    return 1;
  }
  int added = 0, replaced = 0, failed = 0;
  for (const fs::path& dir : *sessions) {
    auto outcome = store->importSession(dir);
    if (!outcome) {
      ++failed;
      std::cerr << "phenoarm-cli db import: skipped " << dir.string() << ": "
                << outcome.error().message << "\n";
      continue;
    }
    ++(*outcome == core::ImportOutcome::Added ? added : replaced);
    std::cout << (*outcome == core::ImportOutcome::Added ? "imported " : "replaced ")
              << dir.string() << "\n";
  }
  std::cout << added << " sessions imported, " << replaced << " replaced, " << failed
            << " failed, in " << store->path().string() << "\n";
  return failed == 0 ? 0 : 1;
}

int runExport(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "db export", kUsage,
                               {"csv", "db", "batch", "plant", "from", "to"}, {}, exit_code);
  if (!args) return exit_code;
  core::SessionSelection selection;
  selection.batch = args->value("batch");
  selection.plant_id = args->value("plant");
  selection.from_date = args->value("from");
  selection.to_date = args->value("to");
  std::string problem;
  if (!args->value("csv")) problem = "--csv OUT.csv is required";
  if (!args->positional().empty())
    problem = "unexpected argument '" + args->positional().front() + "'";
  for (const char* name : {"from", "to"}) {
    if (auto date = args->value(name); date && !core::isIsoDate(*date)) {
      problem =
          std::string("--") + name + " must be a date written YYYY-MM-DD, got '" + *date + "'";
    }
  }
  if (problem.empty() && selection.from_date && selection.to_date &&
      *selection.from_date > *selection.to_date) {
    problem = "--from " + *selection.from_date + " is after --to " + *selection.to_date;
  }
  if (!problem.empty()) {
    std::cerr << "phenoarm-cli db export: " << problem << "\n" << kUsage;
    return 2;
  }
  auto path = databasePath(*args);
  std::error_code ec;
  if (path && !core::isPostgresLocation(path->string()) && !fs::exists(*path, ec)) {
    // Opening would create an empty database; an export from nothing is a mistyped --db.
    std::cerr
        << "phenoarm-cli db export: no trait database at " << path->string()
        << "; record sessions with 'phenoarm-cli db import' first or name the file with --db\n";
    return 1;
  }
  auto store = path ? core::TraitStore::open(*path) : core::Result<core::TraitStore>(path.error());
  auto rows = store ? store->exportRows(selection)
                    : core::Result<std::vector<std::vector<std::string>>>(store.error());
  if (!rows) {
    std::cerr << "phenoarm-cli db export: " << rows.error().message << "\n";
    return 1;
  }
  std::set<std::string> sessions;
  for (const auto& row : *rows) sessions.insert(row.front());
  std::ostringstream csv;
  core::writeCsv(csv, core::traitTableColumns(), *rows);
  const std::string out = *args->value("csv");
  if (auto st = core::writeFileAtomically(out, csv.str()); !st) {
    std::cerr << "phenoarm-cli db export: " << st.error().message << "\n";
    return 1;
  }
  if (rows->empty())
    std::cerr << "phenoarm-cli db export: no stored session matches the selection\n";
  std::cout << "wrote " << rows->size() << " rows from " << sessions.size() << " sessions to "
            << out << "\n";
  return 0;
}

}  // namespace

int runDbCommand(int argc, char** argv) {
  const std::string sub = argc > 2 ? argv[2] : "";
  // The subcommand's own options start after it: shift argv by one for parseCommandArgs.
  if (sub == "import") return runImport(argc - 1, argv + 1);
  if (sub == "export") return runExport(argc - 1, argv + 1);
  if (sub == "--help" || sub == "-h") {
    std::cout << kUsage;
    return 0;
  }
  std::cerr << "phenoarm-cli db: "
            << (sub.empty() ? "say import or export" : "unknown subcommand '" + sub + "'") << "\n"
            << kUsage;
  return 2;
}

}  // namespace phenoarm::app
