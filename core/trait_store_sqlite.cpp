// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store_sqlite.h"

#include <nlohmann/json.hpp>

#include "core/sqlite_statement.h"
#include "core/trait_store_schema.h"
#include "core/utc_time.h"

namespace phenoarm::core {
namespace fs = std::filesystem;
namespace {

/// How long a writer waits for another process's transaction before giving up; an import
/// transaction takes milliseconds, so this only runs out when something hangs.
constexpr int kBusyTimeoutMs = 10000;

/// Inserts `name` into a (key, name-columns) table unless present, and returns its key.
Result<long long> keyOf(sqlite3* db, const fs::path& file, const char* insert_sql,
                        const char* select_sql, const std::string& a,
                        const std::optional<long long>& b = std::nullopt) {
  sqlite::Statement insert(db, insert_sql);
  sqlite::Statement select(db, select_sql);
  insert.bind(1, a);
  select.bind(1, a);
  if (b) {
    insert.bind(2, *b);
    select.bind(2, *b);
  }
  if (insert.step() != SQLITE_DONE || select.step() != SQLITE_ROW)
    return traitStoreError(db, file, "store a plant");
  return select.integer(0);
}

/// The plant's call as stored: "" (a document rebuilt from a schema-1 row) stays NULL.
std::optional<std::string> storedCall(const std::string& call) {
  if (call.empty()) return std::nullopt;
  return call;
}

class SqliteTraitStore final : public TraitStoreBackend {
 public:
  SqliteTraitStore(sqlite3* db, fs::path file) : db_(db), path_(std::move(file)) {}
  ~SqliteTraitStore() override { sqlite3_close_v2(db_); }
  SqliteTraitStore(const SqliteTraitStore&) = delete;
  SqliteTraitStore& operator=(const SqliteTraitStore&) = delete;

  Result<ImportOutcome> importSession(const SessionManifest& m, const TraitsDocument& doc,
                                      const std::string& dir) override;
  Result<std::vector<StoredSession>> readSessions(const SessionSelection& sel) override;
  Result<long long> sessionCount() override;

 private:
  sqlite3* db_;
  fs::path path_;
};

Result<ImportOutcome> SqliteTraitStore::importSession(const SessionManifest& m,
                                                      const TraitsDocument& doc,
                                                      const std::string& dir) {
  sqlite::Transaction tx(db_);
  if (tx.begin() != SQLITE_OK) return traitStoreError(db_, path_, "start writing session " + m.id);

  // Replacing: the cascade removes the old session's plant and leaf rows with it.
  sqlite::Statement remove(db_, "DELETE FROM sessions WHERE session_id = ?1");
  if (remove.bind(1, m.id).step() != SQLITE_DONE)
    return traitStoreError(db_, path_, "replace session " + m.id);
  const bool replaced = sqlite3_changes(db_) > 0;

  auto batch = keyOf(db_, path_, "INSERT OR IGNORE INTO batches(name) VALUES (?1)",
                     "SELECT batch_key FROM batches WHERE name = ?1", m.plant.batch);
  if (!batch) return batch.error();
  auto plant = keyOf(
      db_, path_, "INSERT OR IGNORE INTO plants(plant_id, batch_key) VALUES (?1, ?2)",
      "SELECT plant_key FROM plants WHERE plant_id = ?1 AND batch_key = ?2", m.plant.id, *batch);
  if (!plant) return plant.error();

  sqlite::Statement session(
      db_,
      "INSERT INTO sessions(session_id, plant_key, created_utc, treatment, "
      "days_after_inoculation, operator, session_dir, software, imported_utc) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  session.bind(1, m.id).bind(2, *plant).bind(3, m.created).bind(4, m.plant.treatment);
  if (m.plant.days_after_inoculation) {
    session.bind(5, static_cast<long long>(*m.plant.days_after_inoculation));
  } else {
    session.bindNull(5);
  }
  session.bind(6, m.operator_name).bind(7, dir).bind(8, doc.software).bind(9, utcNow());
  if (session.step() != SQLITE_DONE) return traitStoreError(db_, path_, "store session " + m.id);
  const long long key = sqlite3_last_insert_rowid(db_);

  const PlantTraits& t = doc.traits;
  sqlite::Statement plant_row(
      db_,
      "INSERT INTO plant_traits(session_key, leaf_count, stem_height_m, plant_height_m, "
      "stem_diameter_m, soil_height_m, points_raw, points_kept, warnings_json, diagnosis_call, "
      "infected_probability) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
  plant_row.bind(1, key).bind(2, static_cast<long long>(t.leaf_count)).bind(3, t.stem_height_m);
  plant_row.bind(4, t.plant_height_m)
      .bind(5, t.stem_diameter_m)
      .bind(6, std::optional<double>(t.soil_height_m));
  plant_row.bind(7, static_cast<long long>(doc.points_raw))
      .bind(8, static_cast<long long>(doc.points_kept));
  plant_row.bind(9, nlohmann::json(t.warnings).dump());
  plant_row.bind(10, storedCall(doc.diagnosis.call)).bind(11, doc.diagnosis.infected_probability);
  if (plant_row.step() != SQLITE_DONE)
    return traitStoreError(db_, path_, "store the plant traits of " + m.id);

  sqlite::Statement leaf_row(
      db_,
      "INSERT INTO leaf_traits(session_key, position, leaf_index, length_m, width_m, "
      "area_m2, inclination_rad, azimuth_rad, points, whorl, diagnosis_call, "
      "infected_probability, diagnosis_colour_only) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
  for (std::size_t i = 0; i < t.leaves.size(); ++i) {
    const LeafTraits& leaf = t.leaves[i];
    leaf_row.bind(1, key)
        .bind(2, static_cast<long long>(i))
        .bind(3, static_cast<long long>(leaf.index));
    leaf_row.bind(4, leaf.length_m).bind(5, leaf.width_m).bind(6, leaf.area_m2);
    leaf_row.bind(7, leaf.inclination_rad).bind(8, leaf.azimuth_rad);
    leaf_row.bind(9, static_cast<long long>(leaf.points))
        .bind(10, static_cast<long long>(leaf.whorl));
    // Only what the trait table shows of the leaf's image: its call, probability and basis.
    if (const TraitsLeafDiagnosis* d = leafDiagnosis(doc.diagnosis, leaf.index)) {
      leaf_row.bind(11, d->call).bind(12, d->probability);
      if (d->leaf_colour_only) {
        leaf_row.bind(13, static_cast<long long>(*d->leaf_colour_only));
      } else {
        leaf_row.bindNull(13);
      }
    } else {
      leaf_row.bindNull(11).bindNull(12).bindNull(13);
    }
    if (leaf_row.step() != SQLITE_DONE)
      return traitStoreError(db_, path_, "store the leaf traits of " + m.id);
    leaf_row.reset();
  }

  // A session moved to another plant or batch leaves its old ones without sessions.
  if (sqlite3_exec(db_,
                   "DELETE FROM plants WHERE plant_key NOT IN (SELECT plant_key FROM sessions);"
                   "DELETE FROM batches WHERE batch_key NOT IN (SELECT batch_key FROM plants);",
                   nullptr, nullptr, nullptr) != SQLITE_OK) {
    return traitStoreError(db_, path_, "tidy plants after storing " + m.id);
  }
  if (tx.commit() != SQLITE_OK) return traitStoreError(db_, path_, "commit session " + m.id);
  return replaced ? ImportOutcome::Replaced : ImportOutcome::Added;
}

Result<std::vector<StoredSession>> SqliteTraitStore::readSessions(const SessionSelection& sel) {
  // One read transaction, so a concurrent import cannot show half its sessions to this export.
  if (sqlite3_exec(db_, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return traitStoreError(db_, path_, "start reading");
  }
  struct EndRead {
    sqlite3* db;
    ~EndRead() { sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr); }
  } end_read{db_};

  sqlite::Statement sessions(
      db_,
      "SELECT s.session_key, s.session_id, p.plant_id, b.name, s.treatment, "
      "s.days_after_inoculation, s.created_utc, t.leaf_count, t.stem_height_m, "
      "t.plant_height_m, t.stem_diameter_m, t.diagnosis_call, t.infected_probability "
      "FROM sessions s JOIN plants p ON p.plant_key = s.plant_key "
      "JOIN batches b ON b.batch_key = p.batch_key "
      "JOIN plant_traits t ON t.session_key = s.session_key "
      "WHERE (?1 IS NULL OR b.name = ?1) AND (?2 IS NULL OR p.plant_id = ?2) "
      "AND (?3 IS NULL OR substr(s.created_utc, 1, 10) >= ?3) "
      "AND (?4 IS NULL OR substr(s.created_utc, 1, 10) <= ?4) "
      "ORDER BY s.created_utc, s.session_id");
  sessions.bind(1, sel.batch).bind(2, sel.plant_id).bind(3, sel.from_date).bind(4, sel.to_date);
  sqlite::Statement leaves(
      db_,
      "SELECT leaf_index, length_m, width_m, area_m2, inclination_rad, azimuth_rad, points, "
      "whorl, diagnosis_call, infected_probability, diagnosis_colour_only FROM leaf_traits "
      "WHERE session_key = ?1 ORDER BY position");

  std::vector<StoredSession> out;
  int rc = SQLITE_ROW;
  while ((rc = sessions.step()) == SQLITE_ROW) {
    StoredSession stored;
    SessionManifest& m = stored.manifest;
    m.id = sessions.text(1);
    m.plant.id = sessions.text(2);
    m.plant.batch = sessions.text(3);
    m.plant.treatment = sessions.text(4);
    if (!sessions.isNull(5)) m.plant.days_after_inoculation = static_cast<int>(sessions.integer(5));
    m.created = sessions.text(6);
    TraitsDocument& doc = stored.traits;
    doc.session_id = m.id;
    doc.traits.leaf_count = static_cast<int>(sessions.integer(7));
    doc.traits.stem_height_m = sessions.real(8);
    doc.traits.plant_height_m = sessions.real(9);
    doc.traits.stem_diameter_m = sessions.real(10);
    doc.diagnosis.call = sessions.text(11);  // NULL (stored by schema 1): "", unknown
    doc.diagnosis.infected_probability = sessions.real(12);
    leaves.reset();
    leaves.bind(1, sessions.integer(0));
    int leaf_rc = SQLITE_ROW;
    while ((leaf_rc = leaves.step()) == SQLITE_ROW) {
      LeafTraits leaf;
      leaf.index = static_cast<int>(leaves.integer(0));
      leaf.length_m = leaves.real(1);
      leaf.width_m = leaves.real(2);
      leaf.area_m2 = leaves.real(3);
      leaf.inclination_rad = leaves.real(4);
      leaf.azimuth_rad = leaves.real(5);
      leaf.points = static_cast<std::size_t>(leaves.integer(6));
      leaf.whorl = leaves.integer(7) != 0;
      if (auto p = leaves.real(9)) {
        std::optional<bool> colour_only;  // NULL (stored before schema 3): unknown
        if (!leaves.isNull(10)) colour_only = leaves.integer(10) != 0;
        doc.diagnosis.per_leaf.push_back({leaf.index, "", p, leaves.text(8), "", colour_only});
      }
      doc.traits.leaves.push_back(std::move(leaf));
    }
    if (leaf_rc != SQLITE_DONE) return traitStoreError(db_, path_, "read the leaves of " + m.id);
    out.push_back(std::move(stored));
  }
  if (rc != SQLITE_DONE) return traitStoreError(db_, path_, "read the sessions");
  return out;
}

Result<long long> SqliteTraitStore::sessionCount() {
  sqlite::Statement count(db_, "SELECT count(*) FROM sessions");
  if (count.step() != SQLITE_ROW) return traitStoreError(db_, path_, "count the sessions");
  return count.integer(0);
}

}  // namespace

Result<std::unique_ptr<TraitStoreBackend>> openSqliteTraitStore(const fs::path& file) {
  sqlite3* db = nullptr;
  const int rc =
      sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  // Owns the handle from here, so every return below closes it, even after a failed open.
  std::unique_ptr<TraitStoreBackend> store = std::make_unique<SqliteTraitStore>(db, file);
  if (rc != SQLITE_OK) return traitStoreError(db, file, "open the file");
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  if (auto st = prepareTraitStoreSchema(db, file); !st) return st.error();
  return Result<std::unique_ptr<TraitStoreBackend>>(std::move(store));
}

}  // namespace phenoarm::core
