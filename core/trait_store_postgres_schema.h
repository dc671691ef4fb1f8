// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The PostgreSQL trait store's schema: creation in an empty database and the checks that
// refuse foreign or newer ones. Internal to core/trait_store_postgres.cpp.

#include <string>

#include "core/pg_connection.h"
#include "core/result.h"

namespace phenoarm::core {

/// Key of the transaction-level advisory lock every writer of a PostgreSQL trait database
/// takes first (with kTraitStoreApplicationId): writers wait for each other, as SQLite's do.
inline constexpr int kPostgresWriteLock = 1;

/// An error naming the database, what was being done and the server's message; says to check
/// the server when the connection was lost.
Error postgresStoreError(const pg::Connection& conn, const std::string& where,
                         const std::string& doing, const pg::Rows& rows);

/// Checks that the database is a phenoarm trait database of a schema version this code reads,
/// or one without tables (then creates the schema in one transaction), migrating an older
/// version in one transaction. `where` names it in
/// messages. See TraitStore::open for the failures.
Status preparePostgresTraitStoreSchema(pg::Connection& conn, const std::string& where);

}  // namespace phenoarm::core
