// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The trait database schema version 1 as phenoarm created it (core/trait_store_schema.cpp and
// core/trait_store_postgres_schema.cpp before the diagnosis columns), frozen here so the
// migration tests start from a real version-1 database whatever the code creates today.
// Never edit: a database of this schema exists on stations.

namespace phenoarm::testing {

/// Schema 1 in SQLite; the file is also marked with application_id and user_version = 1.
inline constexpr const char* kTraitStoreV1SqliteSql = R"sql(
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
  warnings_json TEXT NOT NULL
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
  PRIMARY KEY (session_key, position)
) STRICT;
)sql";

/// Schema 1 in PostgreSQL, with its marker table (insert application_id, 1 into it).
inline constexpr const char* kTraitStoreV1PostgresSql = R"sql(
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
  warnings_json text NOT NULL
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
  PRIMARY KEY (session_key, position)
);
)sql";

}  // namespace phenoarm::testing
