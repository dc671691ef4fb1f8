// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store.h"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/sqlite_statement.h"
#include "core/trait_store_schema.h"
#include "core/trait_table.h"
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

}  // namespace

bool isIsoDate(const std::string& text) {
  if (text.size() != 10 || text[4] != '-' || text[7] != '-') return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (text[static_cast<std::size_t>(i)] < '0' || text[static_cast<std::size_t>(i)] > '9')
      return false;
  }
  const int year = std::stoi(text.substr(0, 4)), month = std::stoi(text.substr(5, 2)),
            day = std::stoi(text.substr(8, 2));
  if (month < 1 || month > 12 || day < 1) return false;
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int days[] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return day <= days[month - 1];
}

Result<fs::path> defaultTraitDatabasePath() {
  // The XDG base directory spec says a relative XDG_DATA_HOME is invalid and to be ignored.
  fs::path base;
  const char* xdg = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg && fs::path(xdg).is_absolute()) {
    base = xdg;
  } else if (home && *home) {
    base = fs::path(home) / ".local" / "share";
  } else {
    return makeError(ErrorCode::NotFound,
                     "no place for the trait database: neither XDG_DATA_HOME nor HOME is set; name "
                     "a file with --db");
  }
  const fs::path dir = base / "phenoarm";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    return makeError(ErrorCode::Io,
                     "could not create the folder " + dir.string() + ": " + ec.message());
  return dir / "traits.sqlite";
}

TraitStore::~TraitStore() {
  close();
}

TraitStore::TraitStore(TraitStore&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

TraitStore& TraitStore::operator=(TraitStore&& other) noexcept {
  if (this != &other) {
    close();
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

void TraitStore::close() {
  if (db_) sqlite3_close_v2(db_);
  db_ = nullptr;
}

Result<TraitStore> TraitStore::open(const fs::path& path) {
  if (path.empty()) {
    // SQLite would open a private temporary database and silently lose every write.
    return makeError(ErrorCode::InvalidInput,
                     "no trait database file named; give a path such as traits.sqlite");
  }
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) {
    return makeError(ErrorCode::Io, "trait database " + path.string() +
                                        ": could not create its folder: " + ec.message());
  }
  if (fs::is_directory(path, ec)) {
    return makeError(
        ErrorCode::InvalidInput,
        "trait database " + path.string() + " is a folder; name a file such as traits.sqlite");
  }
  sqlite3* db = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  TraitStore store(db, path);  // closes the handle on every return below, even a failed open
  if (rc != SQLITE_OK) return traitStoreError(db, path, "open the file");
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  if (auto st = prepareTraitStoreSchema(db, path); !st) return st.error();
  return Result<TraitStore>(std::move(store));
}

Result<ImportOutcome> TraitStore::importSession(const fs::path& dir) {
  auto manifest = readSessionManifest(dir);
  if (!manifest) return manifest.error();
  auto traits = readTraits(dir);
  if (!traits) {
    if (traits.error().code != ErrorCode::NotFound) return traits.error();
    return makeError(ErrorCode::NotFound,
                     "session " + dir.string() +
                         " has no results/traits.json; run 'phenoarm-cli process' on it first");
  }
  std::error_code ec;
  const fs::path absolute = fs::absolute(dir, ec);
  return importSession(*manifest, *traits, ec ? dir : absolute);
}

Result<ImportOutcome> TraitStore::importSession(const SessionManifest& m, const TraitsDocument& doc,
                                                const fs::path& dir) {
  if (m.id.empty()) {
    return makeError(ErrorCode::InvalidInput,
                     "session " + dir.string() + " has no id in session.json");
  }
  if (!doc.session_id.empty() && doc.session_id != m.id) {
    return makeError(ErrorCode::InvalidInput, "session " + dir.string() +
                                                  ": results/traits.json belongs to session '" +
                                                  doc.session_id + "', not '" + m.id +
                                                  "'; run 'phenoarm-cli process' on it again");
  }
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
  session.bind(6, m.operator_name).bind(7, dir.string()).bind(8, doc.software).bind(9, utcNow());
  if (session.step() != SQLITE_DONE) return traitStoreError(db_, path_, "store session " + m.id);
  const long long key = sqlite3_last_insert_rowid(db_);

  const PlantTraits& t = doc.traits;
  sqlite::Statement plant_row(
      db_,
      "INSERT INTO plant_traits(session_key, leaf_count, stem_height_m, plant_height_m, "
      "stem_diameter_m, soil_height_m, points_raw, points_kept, warnings_json) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  plant_row.bind(1, key).bind(2, static_cast<long long>(t.leaf_count)).bind(3, t.stem_height_m);
  plant_row.bind(4, t.plant_height_m)
      .bind(5, t.stem_diameter_m)
      .bind(6, std::optional<double>(t.soil_height_m));
  plant_row.bind(7, static_cast<long long>(doc.points_raw))
      .bind(8, static_cast<long long>(doc.points_kept));
  plant_row.bind(9, nlohmann::json(t.warnings).dump());
  if (plant_row.step() != SQLITE_DONE)
    return traitStoreError(db_, path_, "store the plant traits of " + m.id);

  sqlite::Statement leaf_row(
      db_,
      "INSERT INTO leaf_traits(session_key, position, leaf_index, length_m, width_m, "
      "area_m2, inclination_rad, azimuth_rad, points, whorl) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  for (std::size_t i = 0; i < t.leaves.size(); ++i) {
    const LeafTraits& leaf = t.leaves[i];
    leaf_row.bind(1, key)
        .bind(2, static_cast<long long>(i))
        .bind(3, static_cast<long long>(leaf.index));
    leaf_row.bind(4, leaf.length_m).bind(5, leaf.width_m).bind(6, leaf.area_m2);
    leaf_row.bind(7, leaf.inclination_rad).bind(8, leaf.azimuth_rad);
    leaf_row.bind(9, static_cast<long long>(leaf.points))
        .bind(10, static_cast<long long>(leaf.whorl));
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

Result<std::vector<std::vector<std::string>>> TraitStore::exportRows(
    const SessionSelection& sel) const {
  for (const auto* date : {&sel.from_date, &sel.to_date}) {
    if (*date && !isIsoDate(**date)) {
      return makeError(ErrorCode::InvalidInput,
                       "date '" + **date + "' is not a calendar date written YYYY-MM-DD");
    }
  }
  if (sel.from_date && sel.to_date && *sel.from_date > *sel.to_date) {
    return makeError(ErrorCode::InvalidInput, "the date range " + *sel.from_date + " to " +
                                                  *sel.to_date +
                                                  " is empty: the start is after the end");
  }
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
      "t.plant_height_m, t.stem_diameter_m "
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
      "whorl FROM leaf_traits WHERE session_key = ?1 ORDER BY position");

  // Rebuild what traitTableRows reads from the files, and let it format the cells.
  std::vector<std::vector<std::string>> rows;
  int rc = SQLITE_ROW;
  while ((rc = sessions.step()) == SQLITE_ROW) {
    SessionManifest m;
    m.id = sessions.text(1);
    m.plant.id = sessions.text(2);
    m.plant.batch = sessions.text(3);
    m.plant.treatment = sessions.text(4);
    if (!sessions.isNull(5)) m.plant.days_after_inoculation = static_cast<int>(sessions.integer(5));
    m.created = sessions.text(6);
    TraitsDocument doc;
    doc.session_id = m.id;
    doc.traits.leaf_count = static_cast<int>(sessions.integer(7));
    doc.traits.stem_height_m = sessions.real(8);
    doc.traits.plant_height_m = sessions.real(9);
    doc.traits.stem_diameter_m = sessions.real(10);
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
      doc.traits.leaves.push_back(std::move(leaf));
    }
    if (leaf_rc != SQLITE_DONE) return traitStoreError(db_, path_, "read the leaves of " + m.id);
    for (auto& row : traitTableRows(m, doc)) rows.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) return traitStoreError(db_, path_, "read the sessions");
  return rows;
}

Result<long long> TraitStore::sessionCount() const {
  sqlite::Statement count(db_, "SELECT count(*) FROM sessions");
  if (count.step() != SQLITE_ROW) return traitStoreError(db_, path_, "count the sessions");
  return count.integer(0);
}

}  // namespace phenoarm::core
