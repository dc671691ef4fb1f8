// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store_schema.h"

#include "core/sqlite_statement.h"
#include "core/trait_store.h"

namespace phenoarm::core {
namespace {

// Values in the program's units (metres, radians), exactly as results/traits.json reads back:
// an export feeds them to traitTableRows, so the CSV cells equal `phenoarm-cli export`'s.
// Treatment and days after inoculation belong to the session as recorded (a plant's can be
// corrected between scans); batches and plants are the identities a selection names.
// STRICT tables make SQLite enforce the declared column types.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE batches (
  batch_key INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE
) STRICT;
CREATE TABLE plants (
  plant_key INTEGER PRIMARY KEY,
  plant_id TEXT NOT NULL,
  batch_key INTEGER NOT NULL REFERENCES batches(batch_key),
  UNIQUE (plant_id, batch_key)
) STRICT;
CREATE TABLE sessions (
  session_key INTEGER PRIMARY KEY,
  session_id TEXT NOT NULL UNIQUE,
  plant_key INTEGER NOT NULL REFERENCES plants(plant_key),
  created_utc TEXT NOT NULL,
  treatment TEXT NOT NULL,
  days_after_inoculation INTEGER,
  operator TEXT NOT NULL,
  session_dir TEXT NOT NULL,
  software TEXT NOT NULL,
  imported_utc TEXT NOT NULL
) STRICT;
CREATE INDEX sessions_by_plant ON sessions(plant_key);
CREATE INDEX sessions_by_created ON sessions(created_utc, session_id);
CREATE TABLE plant_traits (
  session_key INTEGER PRIMARY KEY REFERENCES sessions(session_key) ON DELETE CASCADE,
  leaf_count INTEGER NOT NULL,
  stem_height_m REAL,
  plant_height_m REAL,
  stem_diameter_m REAL,
  soil_height_m REAL NOT NULL,
  points_raw INTEGER NOT NULL,
  points_kept INTEGER NOT NULL,
  warnings_json TEXT NOT NULL,
  diagnosis_call TEXT,
  infected_probability REAL
) STRICT;
CREATE TABLE leaf_traits (
  session_key INTEGER NOT NULL REFERENCES sessions(session_key) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  leaf_index INTEGER NOT NULL,
  length_m REAL,
  width_m REAL,
  area_m2 REAL,
  inclination_rad REAL,
  azimuth_rad REAL,
  points INTEGER NOT NULL,
  whorl INTEGER NOT NULL,
  diagnosis_call TEXT,
  infected_probability REAL,
  diagnosis_colour_only INTEGER,
  PRIMARY KEY (session_key, position)
) STRICT;
)sql";

// Schema 1 -> 2: the diagnosis columns (NULL in a row stored before them: an unknown call,
// exported as an empty cell, until the session is imported again). ADD COLUMN appends, so
// the columns of a migrated table are in the order kSchemaSql creates them.
constexpr const char* kMigrateTo2Sql = R"sql(
ALTER TABLE plant_traits ADD COLUMN diagnosis_call TEXT;
ALTER TABLE plant_traits ADD COLUMN infected_probability REAL;
ALTER TABLE leaf_traits ADD COLUMN diagnosis_call TEXT;
ALTER TABLE leaf_traits ADD COLUMN infected_probability REAL;
)sql";

// Schema 2 -> 3: whether a leaf's call came from its colour alone (NULL before, as above).
constexpr const char* kMigrateTo3Sql = R"sql(
ALTER TABLE leaf_traits ADD COLUMN diagnosis_colour_only INTEGER;
)sql";

/// Runs a one-value query (a PRAGMA, a count) into `out`; returns SQLite's code.
int queryInt(sqlite3* db, const char* sql, long long& out) {
  sqlite::Statement q(db, sql);
  const int rc = q.step();
  if (rc != SQLITE_ROW) return rc;
  out = q.integer(0);
  return SQLITE_OK;
}

Error notOurs(const std::filesystem::path& file, const std::string& why) {
  return makeError(ErrorCode::InvalidInput,
                   "trait database " + file.string() + ": " + why +
                       "; choose another database file or move this one away");
}

}  // namespace

Error traitStoreError(sqlite3* db, const std::filesystem::path& file, const std::string& doing,
                      ErrorCode code) {
  return makeError(code, "trait database " + file.string() + ": could not " + doing +
                             " (SQLite: " + sqlite3_errmsg(db) + ")");
}

Status prepareTraitStoreSchema(sqlite3* db, const std::filesystem::path& file) {
  long long version = 0, app_id = 0, objects = 0;
  // The first read of the header is where SQLite notices a file that is no database.
  if (int rc = queryInt(db, "PRAGMA user_version", version); rc != SQLITE_OK) {
    if ((rc & 0xff) == SQLITE_NOTADB || (rc & 0xff) == SQLITE_CORRUPT) {
      return notOurs(file,
                     std::string("not an SQLite database (SQLite: ") + sqlite3_errmsg(db) + ")");
    }
    return traitStoreError(db, file, "read the schema version");
  }
  if (queryInt(db, "PRAGMA application_id", app_id) != SQLITE_OK ||
      queryInt(db, "SELECT count(*) FROM sqlite_schema", objects) != SQLITE_OK) {
    return traitStoreError(db, file, "read the schema");
  }
  if (version > kTraitStoreSchemaVersion && app_id == kTraitStoreApplicationId) {
    return makeError(
        ErrorCode::Unsupported,
        "trait database " + file.string() + " was written by a newer phenoarm (schema version " +
            std::to_string(version) + ", this one reads up to " +
            std::to_string(kTraitStoreSchemaVersion) + "); update phenoarm or choose another file");
  }
  if (app_id != kTraitStoreApplicationId && (objects > 0 || version != 0 || app_id != 0)) {
    return notOurs(file, "an SQLite database of another program, not a phenoarm trait database");
  }

  // Write-ahead logging: the GUI can read while `phenoarm-cli db import` writes, and a crash
  // mid-transaction leaves only uncommitted log frames that the next open ignores. The default
  // synchronous=FULL keeps a committed session through a power cut too. On a file system
  // without shared memory (some network mounts) SQLite keeps its rollback journal, which is
  // just as crash-safe, so the mode it answers is not checked.
  if (sqlite3_exec(db, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr) != SQLITE_OK ||
      sqlite3_exec(db, "PRAGMA foreign_keys=ON", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return traitStoreError(db, file, "set up the connection");
  }
  if (version == kTraitStoreSchemaVersion) return Ok{};

  // A new file: create the schema; an older one: migrate it, keeping every row. Both in one
  // transaction, re-reading the version inside it in case another process did so meanwhile.
  sqlite::Transaction tx(db);
  if (tx.begin() != SQLITE_OK) return traitStoreError(db, file, "start creating the schema");
  if (queryInt(db, "PRAGMA user_version", version) != SQLITE_OK)
    return traitStoreError(db, file, "read the schema");
  const std::string set_version =
      "PRAGMA user_version=" + std::to_string(kTraitStoreSchemaVersion) + ";";
  if (version == 0) {
    const std::string pragmas =
        "PRAGMA application_id=" + std::to_string(kTraitStoreApplicationId) + "; " + set_version;
    if (sqlite3_exec(db, kSchemaSql, nullptr, nullptr, nullptr) != SQLITE_OK ||
        sqlite3_exec(db, pragmas.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
      return traitStoreError(db, file, "create the schema");
    }
  } else if (version < kTraitStoreSchemaVersion) {
    const std::string doing = "migrate the schema from version " + std::to_string(version) +
                              " to " + std::to_string(kTraitStoreSchemaVersion) +
                              " (the file is unchanged; check that it is writable)";
    if ((version < 2 && sqlite3_exec(db, kMigrateTo2Sql, nullptr, nullptr, nullptr) != SQLITE_OK) ||
        sqlite3_exec(db, kMigrateTo3Sql, nullptr, nullptr, nullptr) != SQLITE_OK ||
        sqlite3_exec(db, set_version.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
      return traitStoreError(db, file, doing);
    }
  }
  if (tx.commit() != SQLITE_OK) return traitStoreError(db, file, "create the schema");
  return Ok{};
}

}  // namespace phenoarm::core
