// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The trait store on a PostgreSQL server (several stations, one database), the same tables as
// the SQLite file. Internal to core/trait_store.cpp.

#include <memory>
#include <string>

#include "core/result.h"
#include "core/trait_store_backend.h"

namespace phenoarm::core {

/// Connects to the database `uri` names (a libpq URI, postgresql://user:password@host:port/db;
/// the database must exist) and creates the schema in it when it has no tables. Fails as
/// TraitStore::open describes for a server.
Result<std::unique_ptr<TraitStoreBackend>> openPostgresTraitStore(const std::string& uri);

/// `uri` for messages and TraitStore::path(): without the password.
std::string postgresDisplayName(const std::string& uri);

}  // namespace phenoarm::core
