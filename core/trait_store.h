// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/session.h"
#include "core/traits_io.h"

namespace phenoarm::core {

class TraitStoreBackend;

/// Version of the trait database schema this code writes (SQLite: `PRAGMA user_version`;
/// PostgreSQL: the phenoarm_trait_store table); databases with a newer version are refused,
/// older ones are migrated on open, in one transaction, keeping every row. Version 2 added
/// the diagnosis columns, version 3 whether a leaf's call came from its colour alone;
/// sessions stored by an older version export those cells empty until imported again.
inline constexpr int kTraitStoreSchemaVersion = 3;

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

/// True when `location` names a PostgreSQL server rather than a file: a libpq connection URI,
/// `postgresql://[user[:password]@][host][:port][/database][?param=value...]` or `postgres://...`.
bool isPostgresLocation(const std::string& location);

/// The database the GUI and `phenoarm-cli db` share when none is named:
/// `$XDG_DATA_HOME/phenoarm/traits.sqlite`, else `~/.local/share/phenoarm/traits.sqlite`.
/// Creates the folder. Fails with NotFound when neither XDG_DATA_HOME (absolute) nor HOME is
/// set, and with Io when the folder cannot be created.
Result<std::filesystem::path> defaultTraitDatabasePath();

/// The trait database: batches, plants, sessions, plant traits and leaf traits, in an SQLite
/// file (one station) or on a PostgreSQL server (several stations, one database), the same
/// tables in both. Values are stored in typed columns in the program's units (metres,
/// radians) exactly as results/traits.json reads back, so an export reproduces the cells of
/// core::traitTableRows bit for bit, whichever the backend. Every write is one transaction: a
/// crash leaves the database as it was before the write or after it, never between. Not
/// thread-safe: one object per thread; several processes or stations may share a database
/// (writers wait up to a few seconds for each other).
class TraitStore {
 public:
  TraitStore();
  ~TraitStore();
  TraitStore(TraitStore&& other) noexcept;
  TraitStore& operator=(TraitStore&& other) noexcept;
  TraitStore(const TraitStore&) = delete;
  TraitStore& operator=(const TraitStore&) = delete;

  /// Opens the database at `path`: a file (created with its folder when missing), or, when
  /// isPostgresLocation(path), a database on a PostgreSQL server (which must exist). Creates
  /// the schema in a new or empty database and migrates one of an older schema version. Fails with InvalidInput when the file or database
  /// is not a phenoarm trait database (another program's, or no SQLite file at all) or the URI
  /// is malformed, Unsupported when a newer phenoarm wrote it, and Io when it cannot be opened
  /// or the server cannot be reached; the message names the file or server (never the
  /// password) and what to do.
  static Result<TraitStore> open(const std::filesystem::path& path);

  /// The file this store was opened on; for a PostgreSQL store its URI without the password.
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
  TraitStore(std::unique_ptr<TraitStoreBackend> backend, std::filesystem::path path);

  std::unique_ptr<TraitStoreBackend> backend_;
  std::filesystem::path path_;
};

}  // namespace phenoarm::core
