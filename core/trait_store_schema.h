// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The trait store's schema: creation in a new file and the checks that refuse foreign or
// newer files. Internal to core/trait_store.cpp.

#include <filesystem>
#include <string>

#include "core/result.h"

struct sqlite3;

namespace phenoarm::core {

/// `PRAGMA application_id` of phenoarm trait databases ("PhTr"), so `file(1)` and this code
/// tell them from other SQLite files.
inline constexpr int kTraitStoreApplicationId = 0x50685472;

/// An error naming the database file, what was being done and SQLite's own message.
Error traitStoreError(sqlite3* db, const std::filesystem::path& file, const std::string& doing,
                      ErrorCode code = ErrorCode::Io);

/// Makes an open connection ready: checks that the file is a phenoarm trait database of a
/// schema version this code reads (or a new, empty file, then creates the schema in one
/// transaction), switches on foreign keys and write-ahead logging. See TraitStore::open for
/// the failures.
Status prepareTraitStoreSchema(sqlite3* db, const std::filesystem::path& file);

}  // namespace phenoarm::core
