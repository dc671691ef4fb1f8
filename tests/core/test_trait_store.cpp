// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "core/file_io.h"
#include "core/pipeline.h"
#include "core/trait_table.h"
#include "devices/sim/session_simulator.h"
#include "tests/core/sqlite_crash_vfs.h"
#include "tests/core/trait_store_sessions.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using phenoarm::testing::SessionSpec;
using phenoarm::testing::tableFromFiles;
using phenoarm::testing::TempDir;
using phenoarm::testing::writeProcessedSession;
using Rows = std::vector<std::vector<std::string>>;

Rows exportAll(const fs::path& db, const SessionSelection& selection = {}) {
  auto store = TraitStore::open(db);
  if (!store) throw std::runtime_error(store.error().message);
  auto rows = store->exportRows(selection);
  if (!rows) throw std::runtime_error(rows.error().message);
  return *rows;
}

/// A one-number query on a plain SQLite connection, to look behind the store's back.
long long queryNumber(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  long long value = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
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

std::string integrityCheck(const fs::path& db) {
  sqlite3* h = nullptr;
  std::string answer = "cannot open";
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_stmt* q = nullptr;
    if (sqlite3_prepare_v2(h, "PRAGMA integrity_check", -1, &q, nullptr) == SQLITE_OK &&
        sqlite3_step(q) == SQLITE_ROW) {
      answer = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    }
    sqlite3_finalize(q);
  }
  sqlite3_close(h);
  return answer;
}

Status execSql(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  int rc = sqlite3_open(db.c_str(), &h);
  if (rc == SQLITE_OK) rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr);
  sqlite3_close(h);
  if (rc != SQLITE_OK) return makeError(ErrorCode::Io, "sqlite " + std::to_string(rc));
  return Ok{};
}

TEST(TraitStore, ExportEqualsTheTraitTableOfTheSameSessions) {
  TempDir tmp("store");
  // Imported out of time order, two at the same time: the export sorts by creation, then id.
  const fs::path late =
      writeProcessedSession(tmp.path(), {"12B", "2", "2026-12-15T08:00:00Z", 4, 2, true, true});
  const fs::path early =
      writeProcessedSession(tmp.path(), {"11A", "1", "2026-12-14T10:03:22Z", 3, 1, true});
  const fs::path tie =
      writeProcessedSession(tmp.path(), {"10C", "1", "2026-12-14T10:03:22Z", 2, 3});
  auto store = TraitStore::open(tmp.path() / "traits.sqlite");
  ASSERT_TRUE(store.ok()) << store.error().message;
  for (const fs::path& dir : {late, early, tie}) {
    auto outcome = store->importSession(dir);
    ASSERT_TRUE(outcome.ok()) << outcome.error().message;
    EXPECT_EQ(*outcome, ImportOutcome::Added);
  }
  auto rows = store->exportRows({});
  ASSERT_TRUE(rows.ok()) << rows.error().message;
  // "..._10C" sorts before "..._11A" at the same creation time.
  const Rows expected = tableFromFiles({tie, early, late});
  ASSERT_EQ(rows->size(), 3u + 4u + 2u + 3u);  // a plant row per session plus its leaves
  EXPECT_EQ(*rows, expected);
  for (const auto& row : *rows) EXPECT_EQ(row.size(), traitTableColumns().size());
  // The diagnosed session's calls went through the database (the table of its files has them).
  EXPECT_EQ((*rows)[3][18], "positive");  // 11A's plant row, after 10C's plant and two leaves
  EXPECT_EQ((*rows)[4][18], "positive");  // its leaf 1
  EXPECT_EQ((*rows)[0][18], "not_run");   // 10C, never diagnosed
  EXPECT_EQ((*rows)[4][20], "false");     // 11A's leaf 1, from texture windows
  EXPECT_EQ((*rows)[8][20], "true");      // 12B's leaf 1, from its colour alone

  // A new connection (the GUI's, tomorrow's) reads the same.
  store = TraitStore::open(tmp.path() / "traits.sqlite");
  ASSERT_TRUE(store.ok()) << store.error().message;
  EXPECT_EQ(exportAll(tmp.path() / "traits.sqlite"), expected);
}

TEST(ProcessSession, ReprocessingKeepsTheDiagnosisOfTheLeafImages) {
  // The diagnosis is made from the leaf images, not the 3D data: a new pipeline run must not
  // reset it to not_run (it once did, losing the call until 'diagnose' ran again).
  TempDir tmp("reprocess_diag");
  devices::sim::SimulatedSessionParams params;
  params.plant.stage = devices::sim::GrowthStage::V2;
  NullProgress progress;
  auto dir = devices::sim::simulateSession(params, 6, tmp.path(), "2026-12-14T10:00:00Z", progress);
  ASSERT_TRUE(dir.ok()) << dir.error().message;
  auto first = processSession(*dir, PipelineParams{}, progress);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(first->diagnosis.call, "not_run");
  TraitsDocument diagnosed = *first;
  diagnosed.diagnosis.call = "positive";
  diagnosed.diagnosis.infected_probability = 0.93;
  diagnosed.diagnosis.per_leaf.push_back({2, "images/leaf_00.png", 0.93, "positive", ""});
  ASSERT_TRUE(writeTraits(*dir, diagnosed).ok());

  PipelineParams changed;
  changed.statistical_outliers.k = 12;  // reprocessed with other parameters
  auto again = processSession(*dir, changed, progress);
  ASSERT_TRUE(again.ok()) << again.error().message;
  auto read = readTraits(*dir);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->diagnosis.call, "positive");
  ASSERT_TRUE(read->diagnosis.infected_probability.has_value());
  EXPECT_DOUBLE_EQ(*read->diagnosis.infected_probability, 0.93);
  ASSERT_EQ(read->diagnosis.per_leaf.size(), 1u);
  EXPECT_EQ(read->diagnosis.per_leaf[0].leaf_index, 2);
  EXPECT_EQ(read->parameters["statistical_outliers"]["k"], 12) << "the traits themselves are new";
}

TEST(TraitStore, SimulatedAndProcessedSessionExportsAsTheTable) {
  TempDir tmp("store_sim");
  devices::sim::SimulatedSessionParams params;
  params.plant.stage = devices::sim::GrowthStage::V2;  // the smallest plant: the fastest run
  NullProgress progress;
  auto dir = devices::sim::simulateSession(params, 5, tmp.path(), "2026-12-14T10:00:00Z", progress);
  ASSERT_TRUE(dir.ok()) << dir.error().message;
  auto processed = processSession(*dir, PipelineParams{}, progress);
  ASSERT_TRUE(processed.ok()) << processed.error().message;
  auto store = TraitStore::open(tmp.path() / "db" / "traits.sqlite");  // the folder is created
  ASSERT_TRUE(store.ok()) << store.error().message;
  ASSERT_TRUE(store->importSession(*dir).ok());
  const Rows expected = tableFromFiles({*dir});
  ASSERT_EQ(expected.size(), 1u + processed->traits.leaves.size());
  EXPECT_EQ(exportAll(store->path()), expected);
}

TEST(TraitStore, ReimportReplacesTheSessionsRowsNeverDuplicates) {
  TempDir tmp("store_re");
  const fs::path db = tmp.path() / "traits.sqlite";
  const fs::path a = writeProcessedSession(tmp.path(), {"11A", "1", "2026-12-14T10:00:00Z", 3, 1});
  const fs::path b = writeProcessedSession(tmp.path(), {"12B", "1", "2026-12-14T11:00:00Z", 2, 2});
  {
    auto store = TraitStore::open(db);
    ASSERT_TRUE(store.ok()) << store.error().message;
    ASSERT_TRUE(store->importSession(a).ok());
    ASSERT_TRUE(store->importSession(b).ok());
    auto again = store->importSession(a);
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(*again, ImportOutcome::Replaced);
    EXPECT_EQ(*store->sessionCount(), 2);
  }
  EXPECT_EQ(exportAll(db), tableFromFiles({a, b}));
  EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM leaf_traits"), 3 + 2);

  // Reprocessing A found one leaf more and other numbers; moved to batch 2 as well.
  const fs::path a2 =
      writeProcessedSession(tmp.path() / "re", {"11A", "2", "2026-12-14T10:00:00Z", 4, 1.5});
  {
    auto store = TraitStore::open(db);
    ASSERT_TRUE(store.ok());
    auto replaced = store->importSession(a2);
    ASSERT_TRUE(replaced.ok()) << replaced.error().message;
    EXPECT_EQ(*replaced, ImportOutcome::Replaced);
  }
  const Rows rows = exportAll(db);
  EXPECT_EQ(rows, tableFromFiles({a2, b}));
  EXPECT_NE(rows, tableFromFiles({a, b}));  // the fixture really changed the values
  EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM sessions"), 2);
  EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM plant_traits"), 2);
  EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM leaf_traits"), 4 + 2);
  // 11A in batch 1 has no session left, so it is gone; batch 1 still holds 12B.
  EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM plants"), 2);
  EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM batches"), 2);
}

TEST(TraitStore, SelectsByBatchPlantAndDateRange) {
  TempDir tmp("store_sel");
  const fs::path db = tmp.path() / "traits.sqlite";
  const fs::path a = writeProcessedSession(tmp.path(), {"11A", "1", "2026-12-10T09:00:00Z", 2, 1});
  const fs::path b = writeProcessedSession(tmp.path(), {"11A", "1", "2026-12-14T23:59:59Z", 3, 2});
  const fs::path c = writeProcessedSession(tmp.path(), {"12B", "2", "2026-12-14T00:00:00Z", 2, 3});
  const fs::path d = writeProcessedSession(tmp.path(), {"12B", "2", "2026-12-20T12:00:00Z", 1, 4});
  {
    auto store = TraitStore::open(db);
    ASSERT_TRUE(store.ok());
    for (const fs::path& dir : {a, b, c, d}) ASSERT_TRUE(store->importSession(dir).ok());
  }
  SessionSelection batch2;
  batch2.batch = "2";
  EXPECT_EQ(exportAll(db, batch2), tableFromFiles({c, d}));
  SessionSelection plant;
  plant.plant_id = "11A";
  EXPECT_EQ(exportAll(db, plant), tableFromFiles({a, b}));
  SessionSelection one_day;  // both ends included, the whole UTC day
  one_day.from_date = "2026-12-14";
  one_day.to_date = "2026-12-14";
  EXPECT_EQ(exportAll(db, one_day), tableFromFiles({c, b}));
  SessionSelection from;
  from.from_date = "2026-12-15";
  EXPECT_EQ(exportAll(db, from), tableFromFiles({d}));
  SessionSelection combined;
  combined.batch = "1";
  combined.to_date = "2026-12-13";
  EXPECT_EQ(exportAll(db, combined), tableFromFiles({a}));
  SessionSelection nobody;
  nobody.plant_id = "99Z";
  EXPECT_TRUE(exportAll(db, nobody).empty());

  auto store = TraitStore::open(db);
  ASSERT_TRUE(store.ok());
  SessionSelection bad;
  bad.from_date = "2026-02-30";
  auto refused = store->exportRows(bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(refused.error().message.find("YYYY-MM-DD"), std::string::npos);
  SessionSelection backwards;
  backwards.from_date = "2026-12-20";
  backwards.to_date = "2026-12-10";
  EXPECT_FALSE(store->exportRows(backwards).ok());
}

TEST(TraitStore, SessionWithoutResultsSaysToProcessItFirst) {
  TempDir tmp("store_nores");
  const fs::path dir = writeProcessedSession(tmp.path(), {});
  fs::remove_all(dir / "results");
  auto store = TraitStore::open(tmp.path() / "traits.sqlite");
  ASSERT_TRUE(store.ok());
  auto outcome = store->importSession(dir);
  ASSERT_FALSE(outcome.ok());
  EXPECT_EQ(outcome.error().code, ErrorCode::NotFound);
  EXPECT_NE(outcome.error().message.find("phenoarm-cli process"), std::string::npos)
      << outcome.error().message;
  EXPECT_NE(outcome.error().message.find(dir.string()), std::string::npos);
  EXPECT_EQ(*store->sessionCount(), 0);
}

TEST(TraitStore, RefusesFilesThatAreNotItsDatabase) {
  TempDir tmp("store_bad");
  const fs::path text = tmp.path() / "notes.sqlite";
  const std::string bytes = "plant 11A looked fine\n";  // more than SQLite's empty-file case
  ASSERT_TRUE(writeFileAtomically(text, bytes).ok());
  auto refused = TraitStore::open(text);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(refused.error().message.find("not an SQLite database"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find(text.string()), std::string::npos);
  EXPECT_EQ(*readWholeFile(text), bytes);  // left untouched

  const fs::path other = tmp.path() / "other.sqlite";  // another program's database
  ASSERT_TRUE(execSql(other, "CREATE TABLE recipes(name TEXT)").ok());
  auto foreign = TraitStore::open(other);
  ASSERT_FALSE(foreign.ok());
  EXPECT_NE(foreign.error().message.find("another program"), std::string::npos)
      << foreign.error().message;

  const fs::path newer = tmp.path() / "newer.sqlite";
  ASSERT_TRUE(TraitStore::open(newer).ok());
  ASSERT_TRUE(
      execSql(newer, "PRAGMA user_version=" + std::to_string(kTraitStoreSchemaVersion + 1)).ok());
  auto future = TraitStore::open(newer);
  ASSERT_FALSE(future.ok());
  EXPECT_EQ(future.error().code, ErrorCode::Unsupported);
  EXPECT_NE(future.error().message.find("newer phenoarm"), std::string::npos)
      << future.error().message;

  auto folder = TraitStore::open(tmp.path());
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.error().message.find("is a folder"), std::string::npos);
}

TEST(TraitStore, DefaultPathFollowsXdgDataHome) {
  TempDir tmp("store_xdg");
  const char* saved_xdg = std::getenv("XDG_DATA_HOME");
  const std::string saved = saved_xdg ? saved_xdg : "";
  ::setenv("XDG_DATA_HOME", tmp.path().c_str(), 1);
  auto path = defaultTraitDatabasePath();
  ::setenv("XDG_DATA_HOME", "relative/ignored", 1);  // the XDG spec: ignore a relative value
  auto fallback = defaultTraitDatabasePath();
  if (saved_xdg) {
    ::setenv("XDG_DATA_HOME", saved.c_str(), 1);
  } else {
    ::unsetenv("XDG_DATA_HOME");
  }
  ASSERT_TRUE(path.ok()) << path.error().message;
  EXPECT_EQ(*path, tmp.path() / "phenoarm" / "traits.sqlite");
  EXPECT_TRUE(fs::is_directory(tmp.path() / "phenoarm"));
  if (const char* home = std::getenv("HOME"); home && fallback.ok()) {
    EXPECT_EQ(*fallback, fs::path(home) / ".local/share/phenoarm/traits.sqlite");
  }
}

TEST(TraitStore, IsoDates) {
  EXPECT_TRUE(isIsoDate("2026-12-14"));
  EXPECT_TRUE(isIsoDate("2024-02-29"));   // leap year
  EXPECT_FALSE(isIsoDate("2026-02-29"));  // not one
  EXPECT_FALSE(isIsoDate("2026-13-01"));
  EXPECT_FALSE(isIsoDate("2026-1-14"));
  EXPECT_FALSE(isIsoDate("14.12.2026"));
}

/// Forks a child that imports `dir` into `db` through the crashing VFS, killed at its
/// `nth_write`-th file write. Returns how the child ended: "killed" before the import
/// returned, "killed after commit" once it had, "finished", or what went wrong.
std::string importInChildKilledAt(const fs::path& db, const fs::path& dir, long nth_write) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return "no pipe";
  const pid_t pid = ::fork();
  if (pid < 0) return "no fork";
  if (pid == 0) {
    ::close(pipe_fds[0]);
    phenoarm::testing::crash_vfs::install(nth_write);
    int code = 0;
    {
      auto store = TraitStore::open(db);
      if (!store || !store->importSession(dir)) {
        code = 3;
      } else if (::write(pipe_fds[1], "c", 1) != 1) {  // committed: what follows is after it
        code = 4;
      }
    }  // closing copies the log into the database: more writes
    ::_exit(code);
  }
  ::close(pipe_fds[1]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  char mark = 0;
  const bool committed = ::read(pipe_fds[0], &mark, 1) == 1;
  ::close(pipe_fds[0]);
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
    return committed ? "killed after commit" : "killed";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "finished";
  return "child failed with status " + std::to_string(status);
}

/// Kills an import at every file write in turn (the first, the second, ...) until one gets
/// past its commit; after each crash the database must check as intact and hold exactly the
/// rows from before, and after the commit exactly those from after.
void crashAtEveryWrite(const fs::path& db, const fs::path& dir, const Rows& before,
                       const Rows& after) {
  int crashes = 0;
  for (long n = 1; n < 1000; ++n) {
    const std::string end = importInChildKilledAt(db, dir, n);
    ASSERT_TRUE(end == "killed" || end == "killed after commit" || end == "finished") << end;
    ASSERT_EQ(integrityCheck(db), "ok") << "crash at write " << n;
    EXPECT_EQ(queryNumber(db, "SELECT count(*) FROM pragma_foreign_key_check"), 0)
        << "crash at write " << n;
    if (end == "killed") {
      ++crashes;
      ASSERT_EQ(exportAll(db), before) << "crash at write " << n << " left part of the import";
      continue;
    }
    EXPECT_EQ(exportAll(db), after) << "write " << n;
    break;
  }
  // A session touches at least the sessions table, its three indexes, plant_traits and
  // leaf_traits: six pages, each a frame of two writes (header, page) in the log.
  EXPECT_GE(crashes, 6);
  ::testing::Test::RecordProperty("crashed_writes_" + dir.filename().string(), crashes);
}

TEST(TraitStore, CrashMidWriteLeavesTheDatabaseAsBefore) {
  TempDir tmp("store_crash");
  const fs::path db = tmp.path() / "traits.sqlite";
  const fs::path a = writeProcessedSession(tmp.path(), {"11A", "1", "2026-12-14T10:00:00Z", 3, 1});
  const fs::path b = writeProcessedSession(tmp.path(), {"12B", "1", "2026-12-14T11:00:00Z", 5, 2});
  const fs::path a2 =
      writeProcessedSession(tmp.path() / "re", {"11A", "1", "2026-12-14T10:00:00Z", 4, 1.5});
  {
    auto store = TraitStore::open(db);
    ASSERT_TRUE(store.ok()) << store.error().message;
    ASSERT_TRUE(store->importSession(a).ok());
  }
  // A new session killed half-way: A intact, B absent.
  crashAtEveryWrite(db, b, tableFromFiles({a}), tableFromFiles({a, b}));
  // Reprocessing A killed half-way: A's old rows intact, not removed and not mixed.
  crashAtEveryWrite(db, a2, tableFromFiles({a, b}), tableFromFiles({a2, b}));
}

}  // namespace
}  // namespace phenoarm::core
