// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store_postgres.h"

#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/pg_connection.h"
#include "core/trait_store_postgres_schema.h"
#include "core/trait_store_schema.h"
#include "core/utc_time.h"

namespace phenoarm::core {
namespace {

/// How long a writer waits for another station's transaction, as the SQLite store waits.
constexpr int kLockTimeoutMs = 10000;

std::string num(long long v) {
  return std::to_string(v);
}

// The selection of core/trait_store_sqlite.cpp, joined to sessions s; parameters are typed because
// a NULL one gives the server nothing to infer a type from.
constexpr const char* kSelection =
    "JOIN plants p ON p.plant_key = s.plant_key "
    "JOIN batches b ON b.batch_key = p.batch_key "
    "WHERE ($1::text IS NULL OR b.name = $1::text) "
    "AND ($2::text IS NULL OR p.plant_id = $2::text) "
    "AND ($3::text IS NULL OR substr(s.created_utc, 1, 10) >= $3::text) "
    "AND ($4::text IS NULL OR substr(s.created_utc, 1, 10) <= $4::text) ";

/// The plant's call as stored: "" (a document rebuilt from a schema-1 row) stays NULL.
pg::Param storedCall(const std::string& call) {
  pg::Param p;
  if (!call.empty()) p = call;
  return p;
}

class PostgresTraitStore final : public TraitStoreBackend {
 public:
  PostgresTraitStore(pg::Connection conn, std::string where)
      : conn_(std::move(conn)), where_(std::move(where)) {}

  Result<ImportOutcome> importSession(const SessionManifest& m, const TraitsDocument& doc,
                                      const std::string& dir) override;
  Result<std::vector<StoredSession>> readSessions(const SessionSelection& sel) override;
  Result<long long> sessionCount() override;

 private:
  Error error(const std::string& doing, const pg::Rows& rows) const {
    return postgresStoreError(conn_, where_, doing, rows);
  }
  /// Starts `tx` with `sql`. A connection the server dropped since the last call (a server
  /// restart, an idle timeout) shows here, before anything is written: it is reopened once.
  Status start(pg::Transaction& tx, const char* sql, const std::string& doing) {
    {
      pg::Rows first = tx.begin(sql);
      if (first.ok()) return Ok{};
      if (!conn_.lost() || !conn_.reconnectIfLost()) return error(doing, first);
    }
    pg::Rows again = tx.begin(sql);
    if (!again.ok()) return error(doing, again);
    return Ok{};
  }
  /// Inserts the row unless present and returns its key.
  Result<long long> keyOf(const char* insert_sql, const char* select_sql,
                          const std::vector<pg::Param>& params, const std::string& doing);

  pg::Connection conn_;
  std::string where_;
};

Result<long long> PostgresTraitStore::keyOf(const char* insert_sql, const char* select_sql,
                                            const std::vector<pg::Param>& params,
                                            const std::string& doing) {
  if (pg::Rows r = conn_.exec(insert_sql, params); !r.ok()) return error(doing, r);
  pg::Rows key = conn_.exec(select_sql, params);
  if (!key.ok() || key.count() != 1) return error(doing, key);
  return key.integer(0, 0);
}

Result<ImportOutcome> PostgresTraitStore::importSession(const SessionManifest& m,
                                                        const TraitsDocument& doc,
                                                        const std::string& dir) {
  pg::Transaction tx(conn_);
  if (auto st = start(tx, "BEGIN", "start writing session " + m.id); !st) return st.error();
  // Writers queue here, so two stations storing the same new plant cannot both insert it.
  pg::Rows lock = conn_.exec("SELECT pg_advisory_xact_lock($1::int4, $2::int4)",
                             {num(kTraitStoreApplicationId), num(kPostgresWriteLock)});
  if (!lock.ok()) return error("wait for other writers before storing " + m.id, lock);

  // Replacing: the cascade removes the old session's plant and leaf rows with it.
  pg::Rows remove = conn_.exec("DELETE FROM sessions WHERE session_id = $1", {m.id});
  if (!remove.ok()) return error("replace session " + m.id, remove);
  const bool replaced = remove.affected() > 0;

  auto batch = keyOf("INSERT INTO batches(name) VALUES ($1) ON CONFLICT DO NOTHING",
                     "SELECT batch_key FROM batches WHERE name = $1", {m.plant.batch},
                     "store the batch of " + m.id);
  if (!batch) return batch.error();
  auto plant =
      keyOf("INSERT INTO plants(plant_id, batch_key) VALUES ($1, $2) ON CONFLICT DO NOTHING",
            "SELECT plant_key FROM plants WHERE plant_id = $1 AND batch_key = $2",
            {m.plant.id, num(*batch)}, "store the plant of " + m.id);
  if (!plant) return plant.error();

  pg::Param days;
  if (m.plant.days_after_inoculation) days = num(*m.plant.days_after_inoculation);
  pg::Rows session = conn_.exec(
      "INSERT INTO sessions(session_id, plant_key, created_utc, treatment, "
      "days_after_inoculation, operator, session_dir, software, imported_utc) "
      "VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) RETURNING session_key",
      {m.id, num(*plant), m.created, m.plant.treatment, days, m.operator_name, dir, doc.software,
       utcNow()});
  if (!session.ok() || session.count() != 1) return error("store session " + m.id, session);
  const std::string key = session.text(0, 0);

  const PlantTraits& t = doc.traits;
  pg::Rows plant_row = conn_.exec(
      "INSERT INTO plant_traits(session_key, leaf_count, stem_height_m, plant_height_m, "
      "stem_diameter_m, soil_height_m, points_raw, points_kept, warnings_json, diagnosis_call, "
      "infected_probability) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11)",
      {key, num(t.leaf_count), pg::floatParam(t.stem_height_m), pg::floatParam(t.plant_height_m),
       pg::floatParam(t.stem_diameter_m), pg::floatText(t.soil_height_m),
       num(static_cast<long long>(doc.points_raw)), num(static_cast<long long>(doc.points_kept)),
       nlohmann::json(t.warnings).dump(), storedCall(doc.diagnosis.call),
       pg::floatParam(doc.diagnosis.infected_probability)});
  if (!plant_row.ok()) return error("store the plant traits of " + m.id, plant_row);

  for (std::size_t i = 0; i < t.leaves.size(); ++i) {
    const LeafTraits& leaf = t.leaves[i];
    // Only what the trait table shows of the leaf's image: its call, probability and basis.
    const TraitsLeafDiagnosis* d = leafDiagnosis(doc.diagnosis, leaf.index);
    pg::Param leaf_call, colour_only;
    if (d) {
      leaf_call = d->call;
      if (d->leaf_colour_only) colour_only = std::string(*d->leaf_colour_only ? "true" : "false");
    }
    pg::Rows leaf_row = conn_.exec(
        "INSERT INTO leaf_traits(session_key, position, leaf_index, length_m, width_m, "
        "area_m2, inclination_rad, azimuth_rad, points, whorl, diagnosis_call, "
        "infected_probability, diagnosis_colour_only) "
        "VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13)",
        {key, num(static_cast<long long>(i)), num(leaf.index), pg::floatParam(leaf.length_m),
         pg::floatParam(leaf.width_m), pg::floatParam(leaf.area_m2),
         pg::floatParam(leaf.inclination_rad), pg::floatParam(leaf.azimuth_rad),
         num(static_cast<long long>(leaf.points)), num(leaf.whorl ? 1 : 0), leaf_call,
         pg::floatParam(d ? d->probability : std::nullopt), colour_only});
    if (!leaf_row.ok()) return error("store the leaf traits of " + m.id, leaf_row);
  }

  // A session moved to another plant or batch leaves its old ones without sessions.
  pg::Rows tidy = conn_.exec(
      "DELETE FROM plants WHERE plant_key NOT IN (SELECT plant_key FROM sessions);"
      "DELETE FROM batches WHERE batch_key NOT IN (SELECT batch_key FROM plants);");
  if (!tidy.ok()) return error("tidy plants after storing " + m.id, tidy);
  if (std::string why; !tx.commit(why)) {
    return makeError(ErrorCode::Io, "trait database " + where_ + ": could not commit session " +
                                        m.id + " (PostgreSQL: " + why + ")");
  }
  return replaced ? ImportOutcome::Replaced : ImportOutcome::Added;
}

Result<std::vector<StoredSession>> PostgresTraitStore::readSessions(const SessionSelection& sel) {
  // One snapshot for both queries, so a concurrent import shows all of a session or none.
  pg::Transaction tx(conn_);
  if (auto st = start(tx, "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY", "start reading"); !st)
    return st.error();
  const std::vector<pg::Param> params = {sel.batch, sel.plant_id, sel.from_date, sel.to_date};
  pg::Rows sessions = conn_.exec(
      std::string("SELECT s.session_key, s.session_id, p.plant_id, b.name, s.treatment, "
                  "s.days_after_inoculation, s.created_utc, t.leaf_count, t.stem_height_m, "
                  "t.plant_height_m, t.stem_diameter_m, t.diagnosis_call, "
                  "t.infected_probability FROM sessions s "
                  "JOIN plant_traits t ON t.session_key = s.session_key ") +
          kSelection + "ORDER BY s.created_utc COLLATE \"C\", s.session_id COLLATE \"C\"",
      params);
  if (!sessions.ok()) return error("read the sessions", sessions);
  // Every selected session's leaves in one query rather than one query per session: a server
  // across the network answers each in a round trip.
  pg::Rows leaves = conn_.exec(
      std::string("SELECT l.session_key, l.leaf_index, l.length_m, l.width_m, l.area_m2, "
                  "l.inclination_rad, l.azimuth_rad, l.points, l.whorl, l.diagnosis_call, "
                  "l.infected_probability, l.diagnosis_colour_only FROM leaf_traits l "
                  "JOIN sessions s ON s.session_key = l.session_key ") +
          kSelection + "ORDER BY l.session_key, l.position",
      params);
  if (!leaves.ok()) return error("read the leaves", leaves);

  std::vector<StoredSession> out(static_cast<std::size_t>(sessions.count()));
  std::unordered_map<long long, std::size_t> index_of;
  for (int r = 0; r < sessions.count(); ++r) {
    StoredSession& stored = out[static_cast<std::size_t>(r)];
    index_of[sessions.integer(r, 0)] = static_cast<std::size_t>(r);
    SessionManifest& m = stored.manifest;
    m.id = sessions.text(r, 1);
    m.plant.id = sessions.text(r, 2);
    m.plant.batch = sessions.text(r, 3);
    m.plant.treatment = sessions.text(r, 4);
    if (!sessions.isNull(r, 5))
      m.plant.days_after_inoculation = static_cast<int>(sessions.integer(r, 5));
    m.created = sessions.text(r, 6);
    TraitsDocument& doc = stored.traits;
    doc.session_id = m.id;
    doc.traits.leaf_count = static_cast<int>(sessions.integer(r, 7));
    doc.traits.stem_height_m = sessions.real(r, 8);
    doc.traits.plant_height_m = sessions.real(r, 9);
    doc.traits.stem_diameter_m = sessions.real(r, 10);
    doc.diagnosis.call = sessions.text(r, 11);  // NULL (stored by schema 1): "", unknown
    doc.diagnosis.infected_probability = sessions.real(r, 12);
  }
  for (int r = 0; r < leaves.count(); ++r) {
    auto it = index_of.find(leaves.integer(r, 0));
    if (it == index_of.end()) continue;  // both queries read one snapshot: cannot happen
    LeafTraits leaf;
    leaf.index = static_cast<int>(leaves.integer(r, 1));
    leaf.length_m = leaves.real(r, 2);
    leaf.width_m = leaves.real(r, 3);
    leaf.area_m2 = leaves.real(r, 4);
    leaf.inclination_rad = leaves.real(r, 5);
    leaf.azimuth_rad = leaves.real(r, 6);
    leaf.points = static_cast<std::size_t>(leaves.integer(r, 7));
    leaf.whorl = leaves.integer(r, 8) != 0;
    TraitsDocument& doc = out[it->second].traits;
    if (auto p = leaves.real(r, 10)) {
      std::optional<bool> colour_only;  // NULL (stored before schema 3): unknown
      if (!leaves.isNull(r, 11)) colour_only = leaves.text(r, 11) == "t";
      doc.diagnosis.per_leaf.push_back({leaf.index, "", p, leaves.text(r, 9), "", colour_only});
    }
    doc.traits.leaves.push_back(std::move(leaf));
  }
  return out;
}

Result<long long> PostgresTraitStore::sessionCount() {
  pg::Transaction tx(conn_);
  if (auto st = start(tx, "BEGIN READ ONLY", "count the sessions"); !st) return st.error();
  pg::Rows count = conn_.exec("SELECT count(*) FROM sessions");
  if (!count.ok() || count.count() != 1) return error("count the sessions", count);
  return count.integer(0, 0);
}

}  // namespace

Result<std::unique_ptr<TraitStoreBackend>> openPostgresTraitStore(const std::string& uri) {
  auto conn = pg::Connection::open(uri, kLockTimeoutMs);
  if (!conn) return conn.error();
  const std::string where = pg::displayName(uri);
  if (auto st = preparePostgresTraitStoreSchema(*conn, where); !st) return st.error();
  std::unique_ptr<TraitStoreBackend> store =
      std::make_unique<PostgresTraitStore>(std::move(*conn), where);
  return Result<std::unique_ptr<TraitStoreBackend>>(std::move(store));
}

std::string postgresDisplayName(const std::string& uri) {
  return pg::displayName(uri);
}

}  // namespace phenoarm::core
