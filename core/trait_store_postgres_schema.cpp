// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store_postgres_schema.h"

#include "core/trait_store.h"
#include "core/trait_store_schema.h"

namespace phenoarm::core {
namespace {

// The tables of core/trait_store_schema.cpp with PostgreSQL's types: INTEGER is bigint (SQLite
// integers are 64-bit), REAL is double precision (float8, the same IEEE doubles), keys are
// identity columns. Ids and creation times compare byte by byte (COLLATE "C"), as SQLite's
// text does, so exports sort the same whatever the database's locale. The marker table
// stands for SQLite's application_id and user_version.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE phenoarm_trait_store (
  application_id integer NOT NULL,
  schema_version integer NOT NULL
);
CREATE TABLE batches (
  batch_key bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  name text NOT NULL UNIQUE
);
CREATE TABLE plants (
  plant_key bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  plant_id text NOT NULL,
  batch_key bigint NOT NULL REFERENCES batches(batch_key),
  UNIQUE (plant_id, batch_key)
);
CREATE TABLE sessions (
  session_key bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  session_id text COLLATE "C" NOT NULL UNIQUE,
  plant_key bigint NOT NULL REFERENCES plants(plant_key),
  created_utc text COLLATE "C" NOT NULL,
  treatment text NOT NULL,
  days_after_inoculation bigint,
  operator text NOT NULL,
  session_dir text NOT NULL,
  software text NOT NULL,
  imported_utc text NOT NULL
);
CREATE INDEX sessions_by_plant ON sessions(plant_key);
CREATE INDEX sessions_by_created ON sessions(created_utc, session_id);
CREATE TABLE plant_traits (
  session_key bigint PRIMARY KEY REFERENCES sessions(session_key) ON DELETE CASCADE,
  leaf_count bigint NOT NULL,
  stem_height_m double precision,
  plant_height_m double precision,
  stem_diameter_m double precision,
  soil_height_m double precision NOT NULL,
  points_raw bigint NOT NULL,
  points_kept bigint NOT NULL,
  warnings_json text NOT NULL,
  diagnosis_call text,
  infected_probability double precision
);
CREATE TABLE leaf_traits (
  session_key bigint NOT NULL REFERENCES sessions(session_key) ON DELETE CASCADE,
  position bigint NOT NULL,
  leaf_index bigint NOT NULL,
  length_m double precision,
  width_m double precision,
  area_m2 double precision,
  inclination_rad double precision,
  azimuth_rad double precision,
  points bigint NOT NULL,
  whorl bigint NOT NULL,
  diagnosis_call text,
  infected_probability double precision,
  diagnosis_colour_only boolean,
  PRIMARY KEY (session_key, position)
);
)sql";

// Schema 1 -> 2, as core/trait_store_schema.cpp migrates an SQLite file.
constexpr const char* kMigrateTo2Sql = R"sql(
ALTER TABLE plant_traits ADD COLUMN diagnosis_call text;
ALTER TABLE plant_traits ADD COLUMN infected_probability double precision;
ALTER TABLE leaf_traits ADD COLUMN diagnosis_call text;
ALTER TABLE leaf_traits ADD COLUMN infected_probability double precision;
)sql";

// Schema 2 -> 3, likewise.
constexpr const char* kMigrateTo3Sql = R"sql(
ALTER TABLE leaf_traits ADD COLUMN diagnosis_colour_only boolean;
)sql";

enum class Found { Ours, Older, Empty };

Error notOurs(const std::string& where, const std::string& why) {
  return makeError(ErrorCode::InvalidInput,
                   "trait database " + where + ": " + why +
                       "; name another database in the setting (an empty one gets the schema)");
}

/// What the database holds: our schema at our version, or no tables at all.
Result<Found> inspect(pg::Connection& conn, const std::string& where) {
  pg::Rows r = conn.exec(
      "SELECT to_regclass('phenoarm_trait_store') IS NOT NULL, "
      "(SELECT count(*) FROM pg_catalog.pg_tables WHERE schemaname = current_schema())");
  if (!r.ok() || r.count() != 1) return postgresStoreError(conn, where, "read the schema", r);
  if (r.text(0, 0) != "t") {
    if (r.integer(0, 1) == 0) return Found::Empty;
    return notOurs(where, "a database of another program, not a phenoarm trait database");
  }
  pg::Rows marker = conn.exec("SELECT application_id, schema_version FROM phenoarm_trait_store");
  if (!marker.ok()) return postgresStoreError(conn, where, "read the schema version", marker);
  if (marker.count() != 1 || marker.integer(0, 0) != kTraitStoreApplicationId)
    return notOurs(where, "its phenoarm_trait_store table is not phenoarm's");
  const long long version = marker.integer(0, 1);
  if (version > kTraitStoreSchemaVersion) {
    return makeError(ErrorCode::Unsupported,
                     "trait database " + where +
                         " was written by a newer phenoarm (schema version " +
                         std::to_string(version) + ", this one reads up to " +
                         std::to_string(kTraitStoreSchemaVersion) +
                         "); update phenoarm or choose another database");
  }
  if (version < 1)
    return notOurs(where,
                   "schema version " + std::to_string(version) + " is not one phenoarm wrote");
  return version < kTraitStoreSchemaVersion ? Found::Older : Found::Ours;
}

}  // namespace

Error postgresStoreError(const pg::Connection& conn, const std::string& where,
                         const std::string& doing, const pg::Rows& rows) {
  std::string message =
      "trait database " + where + ": could not " + doing + " (PostgreSQL: " + rows.error() + ")";
  if (conn.lost())
    message += "; the connection to the server was lost: check that the server is running";
  return makeError(ErrorCode::Io, message);
}

Status preparePostgresTraitStoreSchema(pg::Connection& conn, const std::string& where) {
  auto found = inspect(conn, where);
  if (!found) return found.error();
  if (*found == Found::Ours) return Ok{};

  // An empty database: create the schema; an older one: migrate it, keeping every row (DDL is
  // transactional in PostgreSQL). Unless another station did so since the check: the lock
  // makes the second one wait and then find the tables at the current version.
  pg::Transaction tx(conn);
  if (auto r = tx.begin(); !r.ok())
    return postgresStoreError(conn, where, "start creating the schema", r);
  pg::Rows lock =
      conn.exec("SELECT pg_advisory_xact_lock($1::int4, $2::int4)",
                {std::to_string(kTraitStoreApplicationId), std::to_string(kPostgresWriteLock)});
  if (!lock.ok()) return postgresStoreError(conn, where, "lock the database", lock);
  pg::Rows exists = conn.exec("SELECT to_regclass('phenoarm_trait_store') IS NOT NULL");
  if (!exists.ok() || exists.count() != 1)
    return postgresStoreError(conn, where, "read the schema", exists);
  if (exists.text(0, 0) != "t") {
    if (pg::Rows r = conn.exec(kSchemaSql); !r.ok())
      return postgresStoreError(conn, where, "create the schema", r);
    pg::Rows mark = conn.exec(
        "INSERT INTO phenoarm_trait_store(application_id, schema_version) VALUES ($1, $2)",
        {std::to_string(kTraitStoreApplicationId), std::to_string(kTraitStoreSchemaVersion)});
    if (!mark.ok()) return postgresStoreError(conn, where, "create the schema", mark);
  } else {
    pg::Rows version = conn.exec("SELECT schema_version FROM phenoarm_trait_store");
    if (!version.ok() || version.count() != 1)
      return postgresStoreError(conn, where, "read the schema version", version);
    if (version.integer(0, 0) < kTraitStoreSchemaVersion) {
      const std::string doing = "migrate the schema from version " + version.text(0, 0) +
                                " to " + std::to_string(kTraitStoreSchemaVersion) +
                                " (nothing was changed; the user needs ALTER rights on the tables)";
      if (version.integer(0, 0) < 2) {
        if (pg::Rows r = conn.exec(kMigrateTo2Sql); !r.ok()) return postgresStoreError(conn, where, doing, r);
      }
      if (pg::Rows r = conn.exec(kMigrateTo3Sql); !r.ok()) return postgresStoreError(conn, where, doing, r);
      pg::Rows mark = conn.exec("UPDATE phenoarm_trait_store SET schema_version = $1",
                                {std::to_string(kTraitStoreSchemaVersion)});
      if (!mark.ok()) return postgresStoreError(conn, where, doing, mark);
    }
  }
  if (std::string why; !tx.commit(why)) {
    return makeError(ErrorCode::Io, "trait database " + where +
                                        ": could not create or migrate the schema (PostgreSQL: " + why + ")");
  }
  found = inspect(conn, where);
  if (!found) return found.error();
  if (*found != Found::Ours) return notOurs(where, "the schema was not created or migrated");
  return Ok{};
}

}  // namespace phenoarm::core
