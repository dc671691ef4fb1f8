// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store.h"

#include <cstdlib>
#include <utility>

#include "core/trait_store_backend.h"
#include "core/trait_store_postgres.h"
#include "core/trait_store_sqlite.h"
#include "core/trait_table.h"

namespace phenoarm::core {
namespace fs = std::filesystem;
namespace {

Error notOpen() {
  return makeError(ErrorCode::InvalidInput,
                   "no trait database is open; open one with TraitStore::open first");
}

}  // namespace

bool isIsoDate(const std::string& text) {
  if (text.size() != 10 || text[4] != '-' || text[7] != '-') return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (text[static_cast<std::size_t>(i)] < '0' || text[static_cast<std::size_t>(i)] > '9')
      return false;
  }
  const int year = std::stoi(text.substr(0, 4)), month = std::stoi(text.substr(5, 2)),
            day = std::stoi(text.substr(8, 2));
  if (month < 1 || month > 12 || day < 1) return false;
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int days[] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return day <= days[month - 1];
}

bool isPostgresLocation(const std::string& location) {
  return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0;
}

Result<fs::path> defaultTraitDatabasePath() {
  // The XDG base directory spec says a relative XDG_DATA_HOME is invalid and to be ignored.
  fs::path base;
  const char* xdg = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg && fs::path(xdg).is_absolute()) {
    base = xdg;
  } else if (home && *home) {
    base = fs::path(home) / ".local" / "share";
  } else {
    return makeError(ErrorCode::NotFound,
                     "no place for the trait database: neither XDG_DATA_HOME nor HOME is set; name "
                     "a file with --db");
  }
  const fs::path dir = base / "phenoarm";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    return makeError(ErrorCode::Io,
                     "could not create the folder " + dir.string() + ": " + ec.message());
  return dir / "traits.sqlite";
}

TraitStore::TraitStore() = default;
TraitStore::~TraitStore() = default;
TraitStore::TraitStore(TraitStore&& other) noexcept = default;
TraitStore& TraitStore::operator=(TraitStore&& other) noexcept = default;

TraitStore::TraitStore(std::unique_ptr<TraitStoreBackend> backend, fs::path path)
    : backend_(std::move(backend)), path_(std::move(path)) {}

Result<TraitStore> TraitStore::open(const fs::path& path) {
  if (isPostgresLocation(path.string())) {
    auto server = openPostgresTraitStore(path.string());
    if (!server) return server.error();
    return TraitStore(std::move(*server), postgresDisplayName(path.string()));
  }
  if (path.empty()) {
    // SQLite would open a private temporary database and silently lose every write.
    return makeError(ErrorCode::InvalidInput,
                     "no trait database file named; give a path such as traits.sqlite");
  }
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) {
    return makeError(ErrorCode::Io, "trait database " + path.string() +
                                        ": could not create its folder: " + ec.message());
  }
  if (fs::is_directory(path, ec)) {
    return makeError(
        ErrorCode::InvalidInput,
        "trait database " + path.string() + " is a folder; name a file such as traits.sqlite");
  }
  auto file = openSqliteTraitStore(path);
  if (!file) return file.error();
  return TraitStore(std::move(*file), path);
}

Result<ImportOutcome> TraitStore::importSession(const fs::path& dir) {
  auto manifest = readSessionManifest(dir);
  if (!manifest) return manifest.error();
  auto traits = readTraits(dir);
  if (!traits) {
    if (traits.error().code != ErrorCode::NotFound) return traits.error();
    return makeError(ErrorCode::NotFound,
                     "session " + dir.string() +
                         " has no results/traits.json; run 'phenoarm-cli process' on it first");
  }
  std::error_code ec;
  const fs::path absolute = fs::absolute(dir, ec);
  return importSession(*manifest, *traits, ec ? dir : absolute);
}

Result<ImportOutcome> TraitStore::importSession(const SessionManifest& m, const TraitsDocument& doc,
                                                const fs::path& dir) {
  if (!backend_) return notOpen();
  if (m.id.empty()) {
    return makeError(ErrorCode::InvalidInput,
                     "session " + dir.string() + " has no id in session.json");
  }
  if (!doc.session_id.empty() && doc.session_id != m.id) {
    return makeError(ErrorCode::InvalidInput, "session " + dir.string() +
                                                  ": results/traits.json belongs to session '" +
                                                  doc.session_id + "', not '" + m.id +
                                                  "'; run 'phenoarm-cli process' on it again");
  }
  return backend_->importSession(m, doc, dir.string());
}

Result<std::vector<std::vector<std::string>>> TraitStore::exportRows(
    const SessionSelection& sel) const {
  if (!backend_) return notOpen();
  for (const auto* date : {&sel.from_date, &sel.to_date}) {
    if (*date && !isIsoDate(**date)) {
      return makeError(ErrorCode::InvalidInput,
                       "date '" + **date + "' is not a calendar date written YYYY-MM-DD");
    }
  }
  if (sel.from_date && sel.to_date && *sel.from_date > *sel.to_date) {
    return makeError(ErrorCode::InvalidInput, "the date range " + *sel.from_date + " to " +
                                                  *sel.to_date +
                                                  " is empty: the start is after the end");
  }
  auto sessions = backend_->readSessions(sel);
  if (!sessions) return sessions.error();
  // What traitTableRows reads from the files, rebuilt: it formats the cells, as for export.
  std::vector<std::vector<std::string>> rows;
  for (const StoredSession& s : *sessions) {
    for (auto& row : traitTableRows(s.manifest, s.traits)) rows.push_back(std::move(row));
  }
  return rows;
}

Result<long long> TraitStore::sessionCount() const {
  if (!backend_) return notOpen();
  return backend_->sessionCount();
}

}  // namespace phenoarm::core
