// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The storage side of core::TraitStore: one implementation per database server kind
// (core/trait_store_sqlite.cpp, core/trait_store_postgres.cpp), the same tables in each.
// Internal to the trait store; TraitStore checks the input and formats the export.

#include <string>
#include <vector>

#include "core/result.h"
#include "core/session.h"
#include "core/trait_store.h"
#include "core/traits_io.h"

namespace phenoarm::core {

/// One stored session read back: what traitTableRows needs of session.json and traits.json.
struct StoredSession {
  SessionManifest manifest;
  TraitsDocument traits;
};

/// A connection to one trait database. Not thread-safe, like TraitStore.
class TraitStoreBackend {
 public:
  virtual ~TraitStoreBackend() = default;

  /// Writes the session's rows in one transaction, first removing any rows of the same
  /// session id, and drops plants and batches left without sessions. `m.id` is not empty.
  /// On failure the database is unchanged; the error names the database and the step.
  virtual Result<ImportOutcome> importSession(const SessionManifest& m, const TraitsDocument& doc,
                                              const std::string& dir) = 0;

  /// The selected sessions (dates already checked) with their leaves in stored order,
  /// sessions ordered by `created` then id compared byte by byte, read in one transaction.
  virtual Result<std::vector<StoredSession>> readSessions(const SessionSelection& selection) = 0;

  /// How many sessions are stored.
  virtual Result<long long> sessionCount() = 0;
};

}  // namespace phenoarm::core
