// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Thin RAII helpers over libpq for the PostgreSQL trait store (core/trait_store_postgres*.cpp)
// only; this header includes libpq-fe.h, so it stays out of public headers. Values travel as
// text in both directions: doubles written with the shortest digits that read back to the
// same bits, and read with extra_float_digits set so the server does the same.

#include <libpq-fe.h>

#include <optional>
#include <string>
#include <vector>

#include "core/result.h"

namespace phenoarm::core::pg {

/// A query parameter as text; an empty optional is SQL NULL.
using Param = std::optional<std::string>;

/// `v` as the float8 input syntax reads it back to the same bits (shortest round-trip digits,
/// independent of the C locale; NaN and infinities as PostgreSQL spells them).
std::string floatText(double v);
/// As floatText, NULL for an empty optional.
Param floatParam(const std::optional<double>& v);

/// The location `uri` names, for messages: `postgresql://user@host:port/database`, never the
/// password (nor other parameters). A URI that does not parse is shown with its password
/// replaced by `***`.
std::string displayName(const std::string& uri);

/// A query's outcome, cleared when it goes away. Rows and columns are 0-based.
class Rows {
 public:
  Rows(PGresult* result, std::string connection_error)
      : result_(result), connection_error_(std::move(connection_error)) {}
  ~Rows() { PQclear(result_); }
  Rows(Rows&& other) noexcept;
  Rows& operator=(Rows&&) = delete;
  Rows(const Rows&) = delete;
  Rows& operator=(const Rows&) = delete;

  /// True when the command ran (with or without rows).
  bool ok() const;
  /// The server's (or, without a result, the connection's) message for a failed command.
  std::string error() const;
  int count() const { return result_ ? PQntuples(result_) : 0; }
  /// How many rows an INSERT, UPDATE or DELETE touched.
  long long affected() const;
  /// The command tag: "COMMIT", or "ROLLBACK" for a COMMIT of a failed transaction.
  std::string command() const { return result_ ? PQcmdStatus(result_) : ""; }

  bool isNull(int row, int col) const { return PQgetisnull(result_, row, col) != 0; }
  std::string text(int row, int col) const;
  long long integer(int row, int col) const;
  /// NULL reads as an empty optional; an unreadable number (never sent by the server) as NaN.
  std::optional<double> real(int row, int col) const;

 private:
  PGresult* result_;
  std::string connection_error_;
};

/// One connection to a server, closed when it goes away.
class Connection {
 public:
  /// Connects to the server `uri` names (a libpq URI; connect_timeout defaults to 10 s),
  /// in UTF-8, with exact float output and lock waits bounded to `lock_timeout_ms`. Fails
  /// with InvalidInput for a malformed URI and Io when the server cannot be reached or refuses
  /// the login; the message names the host and port and says what to check.
  static Result<Connection> open(const std::string& uri, int lock_timeout_ms);

  ~Connection() { PQfinish(conn_); }
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&&) = delete;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs `sql` with $1, $2, ... bound to `params` (text, types inferred by the server).
  Rows exec(const std::string& sql, const std::vector<Param>& params = {});

  /// True when the connection to the server is gone (server restarted, network down).
  bool lost() const { return PQstatus(conn_) == CONNECTION_BAD; }
  /// Reconnects when lost(); call only between transactions, never inside one. Returns
  /// whether the connection is usable.
  bool reconnectIfLost();

 private:
  Connection(PGconn* conn, int lock_timeout_ms) : conn_(conn), lock_timeout_ms_(lock_timeout_ms) {}
  Status configure();

  PGconn* conn_;
  int lock_timeout_ms_;
};

/// A transaction, rolled back when it goes away uncommitted.
class Transaction {
 public:
  explicit Transaction(Connection& conn) : conn_(conn) {}
  ~Transaction() {
    if (active_) conn_.exec("ROLLBACK");
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  /// Starts it with `sql` (BEGIN and its options).
  Rows begin(const char* sql = "BEGIN");
  /// Commits; false (with the server's message in `error`) when the server rolled back.
  bool commit(std::string& error);

 private:
  Connection& conn_;
  bool active_ = false;
};

}  // namespace phenoarm::core::pg
