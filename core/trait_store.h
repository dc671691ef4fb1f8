// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/session.h"
#include "core/traits_io.h"

struct sqlite3;

namespace phenoarm::core {

/// Version of the trait database schema this code writes (`PRAGMA user_version`); files with
/// a newer version are refused, older ones would be migrated on open (none exist yet).
inline constexpr int kTraitStoreSchemaVersion = 1;

/// Which stored sessions an export covers; every field is optional and an empty selection is
/// every session. Dates are YYYY-MM-DD and compare with the date part of the session's
/// `created` time (UTC), both ends included.
struct SessionSelection {
  std::optional<std::string> batch;
  std::optional<std::string> plant_id;
  std::optional<std::string> from_date;
  std::optional<std::string> to_date;
};

/// What importing a session did.
enum class ImportOutcome {
  Added,     ///< the session id was not in the database
  Replaced,  ///< the session id was there; its old rows were removed first
};

/// True when `text` is a calendar date written YYYY-MM-DD (month 1-12, day valid for the month).
bool isIsoDate(const std::string& text);

/// The database the GUI and `phenoarm-cli db` share when none is named:
/// `$XDG_DATA_HOME/phenoarm/traits.sqlite`, else `~/.local/share/phenoarm/traits.sqlite`.
/// Creates the folder. Fails with NotFound when neither XDG_DATA_HOME (absolute) nor HOME is
/// set, and with Io when the folder cannot be created.
Result<std::filesystem::path> defaultTraitDatabasePath();

/// The SQLite trait database: batches, plants, sessions, plant traits and leaf traits.
/// Values are stored in typed columns in the program's units (metres, radians) exactly as
/// results/traits.json reads back, so an export reproduces the cells of core::traitTableRows
/// bit for bit. Every write is one transaction: a crash leaves the file as it was before the
/// write or after it, never between. Not thread-safe: one object per thread; several
/// processes may share a file (writers wait up to a few seconds for each other).
class TraitStore {
 public:
  TraitStore() = default;
  ~TraitStore();
  TraitStore(TraitStore&& other) noexcept;
  TraitStore& operator=(TraitStore&& other) noexcept;
  TraitStore(const TraitStore&) = delete;
  TraitStore& operator=(const TraitStore&) = delete;

  /// Opens (creating it and its folder when missing) the database at `path`, and creates the
  /// schema in a new or empty file. Fails with InvalidInput when the file is not an SQLite
  /// database or is one that another program made, Unsupported when a newer phenoarm wrote it,
  /// and Io when it cannot be opened; the message names the file and what to do.
  static Result<TraitStore> open(const std::filesystem::path& path);

  /// The file this store was opened on.
  const std::filesystem::path& path() const { return path_; }

  /// Records a processed session: reads `<dir>/session.json` and `<dir>/results/traits.json`
  /// and writes its rows in one transaction, replacing any rows of the same session id.
  /// Fails with NotFound (saying to run `phenoarm-cli process` first) when the session has no
  /// results, with the reader's error when a file is malformed, and with Io when the database
  /// refuses the write; on failure the database is unchanged.
  Result<ImportOutcome> importSession(const std::filesystem::path& dir);

  /// As importSession(dir) with the documents already in memory; `dir` is only recorded.
  Result<ImportOutcome> importSession(const SessionManifest& manifest, const TraitsDocument& traits,
                                      const std::filesystem::path& dir);

  /// The trait table of the selected sessions: exactly the rows core::traitTableRows gives for
  /// them (columns core::traitTableColumns()), sessions ordered by `created` text (ISO 8601
  /// UTC sorts in time order) then id. Fails with InvalidInput for a malformed date or `from`
  /// after `to`, and Io when the database cannot be read.
  Result<std::vector<std::vector<std::string>>> exportRows(const SessionSelection& selection) const;

  /// How many sessions are stored.
  Result<long long> sessionCount() const;

 private:
  explicit TraitStore(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}
  void close();

  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

}  // namespace phenoarm::core
