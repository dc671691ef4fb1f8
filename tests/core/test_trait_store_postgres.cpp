// SPDX-License-Identifier: GPL-3.0-or-later
// The trait store on PostgreSQL, against a real server: tests/core/postgres_fixture.sh starts
// one on loopback for ctest (test TraitStorePostgresServer) and passes its URI in
// PHENOARM_TEST_POSTGRES; without it these tests report themselves skipped. The behaviour
// tests run on both backends, so SQLite and PostgreSQL are held to the same contract.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "core/pg_connection.h"
#include "core/pipeline.h"
#include "core/trait_store.h"
#include "core/trait_store_schema.h"
#include "devices/sim/session_simulator.h"
#include "tests/core/trait_store_sessions.h"
#include "tests/core/trait_store_v1_schema.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using phenoarm::testing::Rows;
using phenoarm::testing::SessionSpec;
using phenoarm::testing::tableFromFiles;
using phenoarm::testing::kTraitStoreV1PostgresSql;
using phenoarm::testing::kTraitStoreV1SqliteSql;
using phenoarm::testing::TempDir;
using phenoarm::testing::writeProcessedSession;

constexpr const char* kNoServer =
    "PHENOARM_TEST_POSTGRES is not set: no PostgreSQL server to test against (ctest starts one "
    "with tests/core/postgres_fixture.sh; run 'ctest -R TraitStorePostgresServer')";

/// The URI of the test server's database, or nullptr without one.
const char* serverUri() {
  const char* uri = std::getenv("PHENOARM_TEST_POSTGRES");
  return uri && *uri ? uri : nullptr;
}

/// `uri` naming database `name` on the same server (the fixture's URI has no query part).
std::string withDatabase(const std::string& uri, const std::string& name) {
  return uri.substr(0, uri.rfind('/') + 1) + name;
}

/// The current test's name as a database name: lower case letters, digits and underscores.
std::string databaseName(const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "t_" + std::string(info->test_suite_name()) + "_" + info->name() + suffix;
  for (char& c : name) {
    c = std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  }
  return name.substr(0, 63);
}

/// Runs `sql` on `uri` on a plain libpq connection, behind the store's back.
pg::Rows serverExec(const std::string& uri, const std::string& sql,
                    const std::vector<pg::Param>& params = {}) {
  auto conn = pg::Connection::open(uri, 10000);
  if (!conn) throw std::runtime_error(conn.error().message);
  pg::Rows rows = conn->exec(sql, params);
  if (!rows.ok()) throw std::runtime_error(sql + ": " + rows.error());
  return rows;
}

/// A new, empty database on the test server (dropped first if an earlier run left it).
std::string freshDatabase(const std::string& name) {
  serverExec(serverUri(), "DROP DATABASE IF EXISTS " + name + " WITH (FORCE)");
  serverExec(serverUri(), "CREATE DATABASE " + name);
  return withDatabase(serverUri(), name);
}

Status sqliteExec(const std::string& file, const std::string& sql) {
  sqlite3* h = nullptr;
  int rc = sqlite3_open(file.c_str(), &h);
  if (rc == SQLITE_OK) rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr);
  std::string why = sqlite3_errmsg(h);
  sqlite3_close(h);
  if (rc != SQLITE_OK) return makeError(ErrorCode::Io, sql + ": " + why);
  return Ok{};
}

long long sqliteNumber(const std::string& file, const std::string& sql) {
  sqlite3* h = nullptr;
  long long value = -1;
  if (sqlite3_open_v2(file.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_stmt* q = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &q, nullptr) == SQLITE_OK &&
        sqlite3_step(q) == SQLITE_ROW) {
      value = sqlite3_column_int64(q, 0);
    }
    sqlite3_finalize(q);
  }
  sqlite3_close(h);
  return value;
}

Rows exportAll(const std::string& location, const SessionSelection& selection = {}) {
  auto store = TraitStore::open(location);
  if (!store) throw std::runtime_error(store.error().message);
  auto rows = store->exportRows(selection);
  if (!rows) throw std::runtime_error(rows.error().message);
  return *rows;
}

enum class Backend { Sqlite, Postgres };

/// Names the backend in test names and failure messages.
void PrintTo(Backend b, std::ostream* out) {
  *out << (b == Backend::Sqlite ? "SQLite" : "PostgreSQL");
}

/// One behaviour, both backends: the store at location_ is an empty database of its kind.
class TraitStoreBackends : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::Postgres && !serverUri()) GTEST_SKIP() << kNoServer;
    location_ = newLocation("");
  }

  /// An empty database of this backend, `suffix` telling it from the test's others.
  std::string newLocation(const std::string& suffix) {
    if (GetParam() == Backend::Sqlite)
      return (tmp_.path() / ("traits" + suffix + ".sqlite")).string();
    return freshDatabase(databaseName(suffix));
  }
  /// Runs `sql` (this backend's dialect) on location_ behind the store's back.
  void exec(const std::string& sql) const {
    if (GetParam() == Backend::Sqlite) {
      auto st = sqliteExec(location_, sql);
      if (!st) throw std::runtime_error(st.error().message);
    } else {
      serverExec(location_, sql);
    }
  }
  long long number(const std::string& sql) const {
    if (GetParam() == Backend::Sqlite) return sqliteNumber(location_, sql);
    pg::Rows rows = serverExec(location_, sql);
    return rows.count() == 1 ? rows.integer(0, 0) : -1;
  }

  TempDir tmp_{"store_backends"};
  std::string location_;
};

INSTANTIATE_TEST_SUITE_P(, TraitStoreBackends,
                         ::testing::Values(Backend::Sqlite, Backend::Postgres),
                         [](const ::testing::TestParamInfo<Backend>& info) {
                           return info.param == Backend::Sqlite ? "Sqlite" : "Postgres";
                         });

TEST_P(TraitStoreBackends, ReprocessReplacesTheSessionsRowsNeverDuplicates) {
  const fs::path a = writeProcessedSession(tmp_.path(), {"11A", "1", "2026-12-14T10:00:00Z", 3, 1});
  const fs::path b = writeProcessedSession(tmp_.path(), {"12B", "1", "2026-12-14T11:00:00Z", 2, 2});
  {
    auto store = TraitStore::open(location_);
    ASSERT_TRUE(store.ok()) << store.error().message;
    ASSERT_EQ(*store->importSession(a), ImportOutcome::Added);
    ASSERT_EQ(*store->importSession(b), ImportOutcome::Added);
    auto again = store->importSession(a);
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(*again, ImportOutcome::Replaced);
    EXPECT_EQ(*store->sessionCount(), 2);
  }
  EXPECT_EQ(exportAll(location_), tableFromFiles({a, b}));
  EXPECT_EQ(number("SELECT count(*) FROM leaf_traits"), 3 + 2);

  // Reprocessing A found one leaf more and other numbers; moved to batch 2 as well.
  const fs::path a2 =
      writeProcessedSession(tmp_.path() / "re", {"11A", "2", "2026-12-14T10:00:00Z", 4, 1.5});
  auto store = TraitStore::open(location_);
  ASSERT_TRUE(store.ok()) << store.error().message;
  auto replaced = store->importSession(a2);
  ASSERT_TRUE(replaced.ok()) << replaced.error().message;
  EXPECT_EQ(*replaced, ImportOutcome::Replaced);
  const Rows rows = exportAll(location_);
  EXPECT_EQ(rows, tableFromFiles({a2, b}));
  EXPECT_NE(rows, tableFromFiles({a, b}));  // the fixture really changed the values
  EXPECT_EQ(number("SELECT count(*) FROM sessions"), 2);
  EXPECT_EQ(number("SELECT count(*) FROM plant_traits"), 2);
  EXPECT_EQ(number("SELECT count(*) FROM leaf_traits"), 4 + 2);
  // 11A in batch 1 has no session left, so it is gone; batch 1 still holds 12B.
  EXPECT_EQ(number("SELECT count(*) FROM plants"), 2);
  EXPECT_EQ(number("SELECT count(*) FROM batches"), 2);
}

TEST_P(TraitStoreBackends, FailedImportLeavesTheDatabaseUnchanged) {
  const fs::path a = writeProcessedSession(tmp_.path(), {"11A", "1", "2026-12-14T10:00:00Z", 3, 1});
  const fs::path b = writeProcessedSession(tmp_.path(), {"12B", "1", "2026-12-14T11:00:00Z", 2, 2});
  // Both have a 4th leaf, so a trigger refusing leaf 4 fails them after the old session's
  // rows are deleted and the new session, plant traits and three leaves are written.
  const fs::path a2 =
      writeProcessedSession(tmp_.path() / "re", {"11A", "2", "2026-12-14T10:00:00Z", 4, 1.5});
  const fs::path c = writeProcessedSession(tmp_.path(), {"13C", "3", "2026-12-15T09:00:00Z", 5, 3});
  auto store = TraitStore::open(location_);
  ASSERT_TRUE(store.ok()) << store.error().message;
  ASSERT_TRUE(store->importSession(a).ok());
  ASSERT_TRUE(store->importSession(b).ok());
  const Rows before = exportAll(location_);
  ASSERT_EQ(before, tableFromFiles({a, b}));

  if (GetParam() == Backend::Sqlite) {
    exec(
        "CREATE TRIGGER refuse_leaf_4 BEFORE INSERT ON leaf_traits WHEN NEW.leaf_index = 4 "
        "BEGIN SELECT RAISE(ABORT, 'test refuses leaf 4'); END");
  } else {
    exec(
        "CREATE FUNCTION refuse_leaf_4() RETURNS trigger LANGUAGE plpgsql AS $$ BEGIN "
        "IF NEW.leaf_index = 4 THEN RAISE EXCEPTION 'test refuses leaf 4'; END IF; "
        "RETURN NEW; END $$; CREATE TRIGGER refuse_leaf_4 BEFORE INSERT ON leaf_traits "
        "FOR EACH ROW EXECUTE FUNCTION refuse_leaf_4()");
  }
  for (const fs::path& dir : {a2, c}) {
    auto failed = store->importSession(dir);
    ASSERT_FALSE(failed.ok()) << dir;
    EXPECT_EQ(failed.error().code, ErrorCode::Io);
    EXPECT_NE(failed.error().message.find("store the leaf traits of " + dir.filename().string()),
              std::string::npos)
        << failed.error().message;
    EXPECT_NE(failed.error().message.find("test refuses leaf 4"), std::string::npos)
        << failed.error().message;
    EXPECT_EQ(exportAll(location_), before) << "after " << dir;
  }
  EXPECT_EQ(*store->sessionCount(), 2);
  EXPECT_EQ(number("SELECT count(*) FROM leaf_traits"), 3 + 2);
  EXPECT_EQ(number("SELECT count(*) FROM plants"), 2);  // no plant 13C, 11A not moved
  EXPECT_EQ(number("SELECT count(*) FROM batches"), 1);

  // The same connection goes on working once the cause is gone.
  exec(GetParam() == Backend::Sqlite ? "DROP TRIGGER refuse_leaf_4"
                                     : "DROP TRIGGER refuse_leaf_4 ON leaf_traits");
  auto replaced = store->importSession(a2);
  ASSERT_TRUE(replaced.ok()) << replaced.error().message;
  EXPECT_EQ(*replaced, ImportOutcome::Replaced);
  EXPECT_EQ(exportAll(location_), tableFromFiles({a2, b}));
}

TEST_P(TraitStoreBackends, RefusesForeignAndNewerDatabases) {
  ASSERT_TRUE(TraitStore::open(location_).ok());
  exec(GetParam() == Backend::Sqlite
           ? "PRAGMA user_version=" + std::to_string(kTraitStoreSchemaVersion + 1)
           : "UPDATE phenoarm_trait_store SET schema_version = " +
                 std::to_string(kTraitStoreSchemaVersion + 1));
  auto future = TraitStore::open(location_);
  ASSERT_FALSE(future.ok());
  EXPECT_EQ(future.error().code, ErrorCode::Unsupported);
  EXPECT_NE(future.error().message.find("newer phenoarm"), std::string::npos)
      << future.error().message;

  const std::string other = newLocation("_other");  // another program's database
  if (GetParam() == Backend::Sqlite) {
    ASSERT_TRUE(sqliteExec(other, "CREATE TABLE recipes(name TEXT)").ok());
  } else {
    serverExec(other, "CREATE TABLE recipes(name text)");
  }
  auto foreign = TraitStore::open(other);
  ASSERT_FALSE(foreign.ok());
  EXPECT_EQ(foreign.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(foreign.error().message.find("another program"), std::string::npos)
      << foreign.error().message;
}

TEST_P(TraitStoreBackends, Version1DatabaseIsMigratedInPlaceKeepingItsRows) {
  const bool sqlite = GetParam() == Backend::Sqlite;
  // A database as schema 1 left it: its tables, its marker, and one session of two leaves
  // (the second unmeasured), inserted without naming keys so the SQL suits both servers.
  auto createV1 = [&](const std::string& location, const std::string& extra_sql) {
    const std::string marker =
        sqlite ? "PRAGMA application_id=" + std::to_string(kTraitStoreApplicationId) +
                     "; PRAGMA user_version=1;"
               : "INSERT INTO phenoarm_trait_store VALUES (" +
                     std::to_string(kTraitStoreApplicationId) + ", 1);";
    const std::string rows =
        "INSERT INTO batches(name) VALUES ('B1');"
        "INSERT INTO plants(plant_id, batch_key) SELECT 'P1', batch_key FROM batches;"
        "INSERT INTO sessions(session_id, plant_key, created_utc, treatment, "
        "days_after_inoculation, operator, session_dir, software, imported_utc) "
        "SELECT 's1', plant_key, '2026-12-14T10:00:00Z', 'mock', 14, 'op', '/data/s1', "
        "'phenoarm 0.1', '2026-12-14T11:00:00Z' FROM plants;"
        "INSERT INTO plant_traits(session_key, leaf_count, stem_height_m, plant_height_m, "
        "soil_height_m, points_raw, points_kept, warnings_json) "
        "SELECT session_key, 2, 0.125, 0.25, 0.14, 1000, 900, '[]' FROM sessions;"
        "INSERT INTO leaf_traits(session_key, position, leaf_index, length_m, width_m, area_m2, "
        "inclination_rad, azimuth_rad, points, whorl) "
        "SELECT session_key, 0, 1, 0.5, 0.03, 0.0025, 0.25, 1.0, 700, 0 FROM sessions;"
        "INSERT INTO leaf_traits(session_key, position, leaf_index, points, whorl) "
        "SELECT session_key, 1, 2, 650, 1 FROM sessions;";
    const std::string sql = std::string(sqlite ? kTraitStoreV1SqliteSql : kTraitStoreV1PostgresSql) +
                            marker + rows + extra_sql;
    if (sqlite) {
      auto st = sqliteExec(location, sql);
      if (!st) throw std::runtime_error(st.error().message);
    } else {
      serverExec(location, sql);
    }
  };
  auto numberAt = [&](const std::string& location, const std::string& sql) {
    if (sqlite) return sqliteNumber(location, sql);
    pg::Rows rows = serverExec(location, sql);
    return rows.count() == 1 ? rows.integer(0, 0) : -1;
  };
  const std::string version_sql =
      sqlite ? "PRAGMA user_version" : "SELECT schema_version FROM phenoarm_trait_store";
  auto columnCount = [&](const std::string& location, const std::string& table) {
    return numberAt(location, sqlite ? "SELECT count(*) FROM pragma_table_info('" + table + "')"
                                     : "SELECT count(*) FROM information_schema.columns WHERE "
                                       "table_schema = current_schema() AND table_name = '" +
                                           table + "'");
  };
  createV1(location_, "");
  ASSERT_EQ(columnCount(location_, "leaf_traits"), 10);  // schema 1 as frozen

  // Every cell the stored values give (mm, mm2, deg; 0.25 rad = 14.32 deg, 1 rad = 57.30 deg),
  // and the diagnosis columns empty: the call of a session stored before them is unknown.
  const std::vector<std::string> id = {"s1", "P1", "B1", "mock", "14", "2026-12-14T10:00:00Z"};
  auto row = [&](std::vector<std::string> rest) {
    std::vector<std::string> r = id;
    r.insert(r.end(), rest.begin(), rest.end());
    return r;
  };
  const Rows v1_rows = {
      row({"plant", "", "2", "125.0", "250.0", "", "", "", "", "", "", "", "", "", ""}),
      row({"leaf", "1", "", "", "", "", "500.0", "30.0", "2500", "14.3", "57.3", "700", "", "", ""}),
      row({"leaf", "2", "", "", "", "", "", "", "", "", "", "650", "", "", ""})};
  {
    auto store = TraitStore::open(location_);
    ASSERT_TRUE(store.ok()) << store.error().message;
    auto rows = store->exportRows({});
    ASSERT_TRUE(rows.ok()) << rows.error().message;
    EXPECT_EQ(*rows, v1_rows);
  }
  EXPECT_EQ(numberAt(location_, version_sql), kTraitStoreSchemaVersion);
  EXPECT_EQ(columnCount(location_, "plant_traits"), 9 + 2);
  EXPECT_EQ(columnCount(location_, "leaf_traits"), 10 + 3);

  // Migrated once: it opens again as it is, and a session imported now keeps its diagnosis
  // beside the old one's empty cells.
  const fs::path diagnosed =
      writeProcessedSession(tmp_.path(), {"12B", "1", "2026-12-15T08:00:00Z", 2, 1, true, true});
  {
    auto store = TraitStore::open(location_);
    ASSERT_TRUE(store.ok()) << store.error().message;
    ASSERT_TRUE(store->importSession(diagnosed).ok());
  }
  Rows expected = v1_rows;
  for (auto& r : tableFromFiles({diagnosed})) expected.push_back(r);
  const Rows after = exportAll(location_);
  EXPECT_EQ(after, expected);
  EXPECT_EQ(after[3][18], "positive");
  EXPECT_EQ(after[4][20], "true");  // its leaf 1, called from its colour alone

  // A migration that fails half way (this database already has one of the new columns, so the
  // third ALTER fails) changes nothing: same version, no added column, the rows still there.
  const std::string half = newLocation("_half");
  createV1(half, sqlite ? "ALTER TABLE leaf_traits ADD COLUMN diagnosis_call TEXT;"
                        : "ALTER TABLE leaf_traits ADD COLUMN diagnosis_call text;");
  auto failed = TraitStore::open(half);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message.find("migrate the schema from version 1 to 3"),
            std::string::npos)
      << failed.error().message;
  EXPECT_EQ(numberAt(half, version_sql), 1);
  EXPECT_EQ(columnCount(half, "plant_traits"), 9);
  EXPECT_EQ(numberAt(half, "SELECT count(*) FROM leaf_traits"), 2);

  // A database as schema 2 left it, leaf 1 diagnosed: its call and probability are kept, and
  // whether that call came from the leaf's colour alone is unknown (an empty cell).
  const std::string v2 = newLocation("_v2");
  const std::string real = sqlite ? "REAL" : "double precision";
  std::string to_v2;
  for (const char* table : {"plant_traits", "leaf_traits"}) {
    to_v2 += std::string("ALTER TABLE ") + table + " ADD COLUMN diagnosis_call TEXT;" +
             "ALTER TABLE " + table + " ADD COLUMN infected_probability " + real + ";" +
             "UPDATE " + table + " SET diagnosis_call = 'negative', infected_probability = 0.25;";
  }
  to_v2 += "DELETE FROM leaf_traits WHERE leaf_index = 2;";
  to_v2 += sqlite ? "PRAGMA user_version=2;" : "UPDATE phenoarm_trait_store SET schema_version = 2;";
  createV1(v2, to_v2);
  Rows v2_rows = {v1_rows[0], v1_rows[1]};
  for (auto& r : v2_rows) {
    r[18] = "negative";
    r[19] = "0.250";
  }
  EXPECT_EQ(exportAll(v2), v2_rows);
  EXPECT_EQ(numberAt(v2, version_sql), kTraitStoreSchemaVersion);
  EXPECT_EQ(columnCount(v2, "leaf_traits"), 10 + 3);
}

/// The IEEE bits of `v` as PostgreSQL's float8send writes them (big-endian), in hex; empty
/// for a missing value, as the server's NULL reads.
std::string float8Hex(const std::optional<double>& v) {
  if (!v) return "";
  std::uint64_t bits = 0;
  std::memcpy(&bits, &*v, sizeof bits);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(bits));
  return hex;
}

TEST(TraitStorePostgres, SameSessionsGiveTheSameExportAsSqlite) {
  if (!serverUri()) GTEST_SKIP() << kNoServer;
  TempDir tmp("store_pg_same");
  // A real pipeline result (doubles with all their digits), and written sessions with ties:
  // "C3" sorts before "b7" by bytes (SQLite) but after it in an ICU locale (the fixture's).
  devices::sim::SimulatedSessionParams params;
  params.plant.stage = devices::sim::GrowthStage::V2;  // the smallest plant: the fastest run
  NullProgress progress;
  auto sim = devices::sim::simulateSession(params, 5, tmp.path() / "sim", "2026-12-14T10:00:00Z",
                                           progress);
  ASSERT_TRUE(sim.ok()) << sim.error().message;
  ASSERT_TRUE(processSession(*sim, PipelineParams{}, progress).ok());
  const fs::path b7 =
      writeProcessedSession(tmp.path(), {"b7", "1", "2026-12-14T10:03:22Z", 3, 1, true});
  const fs::path c3 = writeProcessedSession(tmp.path(), {"C3", "1", "2026-12-14T10:03:22Z", 2, 3});
  const fs::path late =
      writeProcessedSession(tmp.path(), {"12B", "2", "2026-12-15T08:00:00Z", 4, 2, true, true});
  const std::vector<fs::path> sessions = {late, b7, *sim, c3};

  const std::string sqlite = (tmp.path() / "traits.sqlite").string();
  const std::string server = freshDatabase(databaseName());
  for (const std::string& location : {sqlite, server}) {
    auto store = TraitStore::open(location);
    ASSERT_TRUE(store.ok()) << store.error().message;
    for (const fs::path& dir : sessions) {
      auto outcome = store->importSession(dir);
      ASSERT_TRUE(outcome.ok()) << outcome.error().message;
    }
  }

  // The order SQLite gives (creation time, then id by bytes) is the files' table in that order.
  const Rows all = exportAll(server);
  EXPECT_EQ(all, tableFromFiles({*sim, c3, b7, late}));
  EXPECT_EQ(all, exportAll(sqlite));
  SessionSelection batch1, plant, one_day, later, none;
  batch1.batch = "1";
  plant.plant_id = "C3";
  one_day.from_date = one_day.to_date = "2026-12-14";
  later.from_date = "2026-12-15";
  none.plant_id = "99Z";
  for (const SessionSelection& sel : {batch1, plant, one_day, later, none})
    EXPECT_EQ(exportAll(server, sel), exportAll(sqlite, sel));
  EXPECT_EQ(exportAll(server, plant), tableFromFiles({c3}));  // the selections select
  EXPECT_EQ(exportAll(server, later), tableFromFiles({late}));

  // Another station's connection reads the same; its name for the database hides the password.
  auto station2 = TraitStore::open(server);
  ASSERT_TRUE(station2.ok()) << station2.error().message;
  EXPECT_EQ(*station2->exportRows({}), all);
  const std::string password =
      server.substr(server.find(':', 13) + 1, server.find('@') - server.find(':', 13) - 1);
  ASSERT_FALSE(password.empty());
  EXPECT_EQ(station2->path().string().find(password), std::string::npos) << station2->path();
  EXPECT_NE(station2->path().string().find("127.0.0.1"), std::string::npos);

  // Stored bit for bit, unmeasured values as NULL (the export rounds the cells, so look in
  // the table): the pipeline's leaf lengths, and every written session's missing diameter.
  auto doc = readTraits(*sim);
  auto manifest = readSessionManifest(*sim);
  ASSERT_TRUE(doc.ok() && manifest.ok());
  ASSERT_FALSE(doc->traits.leaves.empty());
  pg::Rows lengths =
      serverExec(server,
                 "SELECT coalesce(encode(float8send(l.length_m), 'hex'), '') FROM leaf_traits l "
                 "JOIN sessions s ON s.session_key = l.session_key WHERE s.session_id = $1 "
                 "ORDER BY l.position",
                 {manifest->id});
  ASSERT_EQ(static_cast<std::size_t>(lengths.count()), doc->traits.leaves.size());
  for (int i = 0; i < lengths.count(); ++i) {
    EXPECT_EQ(lengths.text(i, 0),
              float8Hex(doc->traits.leaves[static_cast<std::size_t>(i)].length_m))
        << "leaf " << i;
  }
  pg::Rows nulls =
      serverExec(server, "SELECT count(*) FROM plant_traits WHERE stem_diameter_m IS NULL");
  EXPECT_EQ(nulls.integer(0, 0), 3 + (doc->traits.stem_diameter_m ? 0 : 1));
}

TEST(TraitStorePostgres, ConnectionDroppedBetweenImportsIsReopened) {
  if (!serverUri()) GTEST_SKIP() << kNoServer;
  TempDir tmp("store_pg_drop");
  const fs::path a = writeProcessedSession(tmp.path(), {"11A", "1", "2026-12-14T10:00:00Z", 3, 1});
  const fs::path b = writeProcessedSession(tmp.path(), {"12B", "1", "2026-12-14T11:00:00Z", 2, 2});
  const std::string server = freshDatabase(databaseName());
  auto store = TraitStore::open(server);
  ASSERT_TRUE(store.ok()) << store.error().message;
  ASSERT_TRUE(store->importSession(a).ok());
  // As a server restart or an idle timeout would: end the store's connection (waiting up to
  // 5 s for it to end); the store notices at its next transaction, before writing anything.
  const auto dropStore = [&] {
    // Two steps: in one query the server may call pg_terminate_backend before the pid filter.
    pg::Rows pids = serverExec(server,
                               "SELECT pid FROM pg_stat_activity WHERE datname = "
                               "current_database() AND pid <> pg_backend_pid()");
    for (int i = 0; i < pids.count(); ++i)
      serverExec(server, "SELECT pg_terminate_backend($1::int4, 5000)", {pids.text(i, 0)});
    return pids.count();
  };
  ASSERT_EQ(dropStore(), 1);  // the store's one connection
  auto outcome = store->importSession(b);
  ASSERT_TRUE(outcome.ok()) << outcome.error().message;
  EXPECT_EQ(*outcome, ImportOutcome::Added);
  ASSERT_EQ(dropStore(), 1);
  EXPECT_EQ(*store->exportRows({}), tableFromFiles({a, b}));
  ASSERT_EQ(dropStore(), 1);
  auto count = store->sessionCount();
  ASSERT_TRUE(count.ok()) << count.error().message;
  EXPECT_EQ(*count, 2);
}

/// A loopback port nothing listens on: bound to find it free, then released.
int closedPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  ::close(fd);
  return port;
}

// Needs no server: nothing may answer.
TEST(TraitStorePostgres, UnreachableServerSaysWhereAndWhatToCheck) {
  const int port = closedPort();
  ASSERT_GT(port, 0);
  auto refused =
      TraitStore::open("postgresql://station:s3cret-pw@127.0.0.1:" + std::to_string(port) +
                       "/traits?connect_timeout=5");
  ASSERT_FALSE(refused.ok());
  const std::string& message = refused.error().message;
  EXPECT_EQ(refused.error().code, ErrorCode::Io);
  EXPECT_NE(message.find("host 127.0.0.1 port " + std::to_string(port)), std::string::npos)
      << message;
  EXPECT_NE(message.find("check that the server is running"), std::string::npos) << message;
  EXPECT_NE(message.find("trait database setting"), std::string::npos) << message;
  EXPECT_EQ(message.find("s3cret-pw"), std::string::npos) << message;

  auto malformed = TraitStore::open("postgres://station:s3cret-pw@127.0.0.1/traits?colour=blue");
  ASSERT_FALSE(malformed.ok());
  EXPECT_EQ(malformed.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(malformed.error().message.find("postgresql://user:password@host:port/database"),
            std::string::npos)
      << malformed.error().message;
  EXPECT_EQ(malformed.error().message.find("s3cret-pw"), std::string::npos)
      << malformed.error().message;
}

TEST(TraitStorePostgres, LocationsNamingAServer) {
  EXPECT_TRUE(isPostgresLocation("postgresql://db.lab/traits"));
  EXPECT_TRUE(isPostgresLocation("postgres://station@10.0.0.5:5433/traits"));
  EXPECT_FALSE(isPostgresLocation("traits.sqlite"));
  EXPECT_FALSE(isPostgresLocation("/data/postgresql://x"));  // a file path that contains it
  EXPECT_FALSE(isPostgresLocation("postgresql:traits"));
}

TEST(TraitStorePostgres, FloatsTravelAsShortestExactText) {
  // 0.1 + 0.2 needs all 17 digits; the other values need the special spellings.
  EXPECT_EQ(pg::floatText(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(pg::floatText(0.14), "0.14");
  EXPECT_EQ(pg::floatText(-1e-300), "-1e-300");
  EXPECT_EQ(pg::floatText(std::numeric_limits<double>::infinity()), "Infinity");
  EXPECT_EQ(pg::floatText(std::nan("")), "NaN");
  EXPECT_FALSE(pg::floatParam(std::nullopt).has_value());  // NULL, not "0"
}

}  // namespace
}  // namespace phenoarm::core
