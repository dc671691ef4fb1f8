// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Thin RAII helpers over the SQLite C API for the trait store (core/trait_store*.cpp) only;
// this header includes sqlite3.h, so it stays out of public headers.

#include <sqlite3.h>

#include <optional>
#include <string>

namespace phenoarm::core::sqlite {

/// A prepared statement, finalized when it goes away. Binding and reading use 1-based
/// parameter indices and 0-based column indices, as SQLite does.
class Statement {
 public:
  /// Prepares `sql`; check rc() for SQLITE_OK.
  Statement(sqlite3* db, const char* sql) {
    rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// The first failing return code of prepare or bind so far, else SQLITE_OK.
  int rc() const { return rc_; }

  Statement& bind(int i, const std::string& text) {
    return keep(
        sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
  }
  Statement& bind(int i, long long value) { return keep(sqlite3_bind_int64(stmt_, i, value)); }
  /// An empty optional binds NULL.
  Statement& bind(int i, const std::optional<double>& value) {
    return keep(value ? sqlite3_bind_double(stmt_, i, *value) : sqlite3_bind_null(stmt_, i));
  }
  Statement& bind(int i, const std::optional<std::string>& text) {
    return text ? bind(i, *text) : bindNull(i);
  }
  Statement& bindNull(int i) { return keep(sqlite3_bind_null(stmt_, i)); }

  /// Runs one step: SQLITE_ROW, SQLITE_DONE, or an error code (also a failed prepare or bind).
  int step() { return rc_ != SQLITE_OK ? rc_ : sqlite3_step(stmt_); }

  /// Resets for another run with new bindings.
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  bool isNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  long long integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::optional<double> real(int col) const {
    if (isNull(col)) return std::nullopt;
    return sqlite3_column_double(stmt_, col);
  }
  std::string text(int col) const {
    const auto* data = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return data ? std::string(data, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
                : std::string();
  }

 private:
  Statement& keep(int rc) {
    if (rc_ == SQLITE_OK) rc_ = rc;
    return *this;
  }

  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_OK;
};

/// A write transaction (BEGIN IMMEDIATE, so a second writer waits at the start rather than
/// failing half-way); rolled back when it goes away uncommitted.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) {}
  ~Transaction() {
    if (active_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  int begin() {
    const int rc = sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    active_ = rc == SQLITE_OK;
    return rc;
  }
  int commit() {
    const int rc = sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) active_ = false;
    return rc;
  }

 private:
  sqlite3* db_;
  bool active_ = false;
};

}  // namespace phenoarm::core::sqlite
