// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The trait store in an SQLite file (the default: one station, no server). Internal to
// core/trait_store.cpp.

#include <filesystem>
#include <memory>

#include "core/result.h"
#include "core/trait_store_backend.h"

namespace phenoarm::core {

/// Opens or creates the SQLite trait database `file` (its folder must exist); fails as
/// TraitStore::open describes for a file.
Result<std::unique_ptr<TraitStoreBackend>> openSqliteTraitStore(const std::filesystem::path& file);

}  // namespace phenoarm::core
