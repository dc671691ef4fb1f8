// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/pg_connection.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace phenoarm::core::pg {
namespace {

/// The first line of a libpq message, without its trailing newline.
std::string firstLine(const char* message) {
  std::string text = message ? message : "";
  if (auto end = text.find('\n'); end != std::string::npos) text.resize(end);
  return text;
}

/// The parameters a URI sets (keyword to value), or the parser's message.
Result<std::map<std::string, std::string>> parseUri(const std::string& uri) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(uri.c_str(), &error);
  if (!options) {
    const std::string why = firstLine(error ? error : "out of memory");
    PQfreemem(error);
    return makeError(ErrorCode::InvalidInput, why);
  }
  std::map<std::string, std::string> set;
  for (const PQconninfoOption* o = options; o->keyword; ++o) {
    if (o->val && *o->val) set[o->keyword] = o->val;
  }
  PQconninfoFree(options);
  return set;
}

std::string valueOr(const std::map<std::string, std::string>& set, const char* key,
                    const std::string& fallback) {
  auto it = set.find(key);
  return it == set.end() ? fallback : it->second;
}

/// `uri` with the password between "user:" and "@" replaced, for a URI libpq cannot parse.
std::string redacted(const std::string& uri) {
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return uri;
  const auto authority = scheme + 3;
  const auto at = uri.find('@', authority);
  const auto colon = uri.find(':', authority);
  if (at == std::string::npos || colon == std::string::npos || colon > at) return uri;
  return uri.substr(0, colon + 1) + "***" + uri.substr(at);
}

/// Keeps libpq's NOTICE lines (e.g. "relation exists, skipping") out of the program's output.
void ignoreNotice(void*, const char*) {}

}  // namespace

std::string floatText(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  char text[32];
  // to_chars without a precision gives the shortest digits that read back to the same bits.
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

Param floatParam(const std::optional<double>& v) {
  return v ? Param(floatText(*v)) : std::nullopt;
}

std::string displayName(const std::string& uri) {
  auto set = parseUri(uri);
  if (!set) return redacted(uri);
  std::string host = valueOr(*set, "host", valueOr(*set, "hostaddr", ""));
  if (host.find(':') != std::string::npos && host.find('/') == std::string::npos)
    host = "[" + host + "]";  // an IPv6 address, as a URI writes it
  const std::string user = valueOr(*set, "user", "");
  const std::string port = valueOr(*set, "port", "");
  return "postgresql://" + (user.empty() ? "" : user + "@") + host +
         (port.empty() ? "" : ":" + port) + "/" + valueOr(*set, "dbname", "");
}

Rows::Rows(Rows&& other) noexcept
    : result_(std::exchange(other.result_, nullptr)),
      connection_error_(std::move(other.connection_error_)) {}

bool Rows::ok() const {
  const ExecStatusType s = result_ ? PQresultStatus(result_) : PGRES_FATAL_ERROR;
  return s == PGRES_COMMAND_OK || s == PGRES_TUPLES_OK;
}

std::string Rows::error() const {
  if (!result_) return firstLine(connection_error_.c_str());
  if (const char* primary = PQresultErrorField(result_, PG_DIAG_MESSAGE_PRIMARY)) return primary;
  const std::string message = firstLine(PQresultErrorMessage(result_));
  return message.empty() ? firstLine(connection_error_.c_str()) : message;
}

long long Rows::affected() const {
  const char* n = result_ ? PQcmdTuples(result_) : "";
  long long value = 0;
  std::from_chars(n, n + std::char_traits<char>::length(n), value);
  return value;
}

std::string Rows::text(int row, int col) const {
  return std::string(PQgetvalue(result_, row, col),
                     static_cast<std::size_t>(PQgetlength(result_, row, col)));
}

long long Rows::integer(int row, int col) const {
  const char* v = PQgetvalue(result_, row, col);
  long long value = 0;
  std::from_chars(v, v + PQgetlength(result_, row, col), value);
  return value;
}

std::optional<double> Rows::real(int row, int col) const {
  if (isNull(row, col)) return std::nullopt;
  const std::string v = text(row, col);
  if (v == "NaN") return std::numeric_limits<double>::quiet_NaN();
  if (v == "Infinity") return std::numeric_limits<double>::infinity();
  if (v == "-Infinity") return -std::numeric_limits<double>::infinity();
  double value = std::numeric_limits<double>::quiet_NaN();
  std::from_chars(v.data(), v.data() + v.size(), value);  // correctly rounded, locale-free
  return value;
}

Result<Connection> Connection::open(const std::string& uri, int lock_timeout_ms) {
  auto set = parseUri(uri);
  if (!set) {
    return makeError(ErrorCode::InvalidInput,
                     "trait database " + redacted(uri) + " is not a valid PostgreSQL URI (" +
                         set.error().message +
                         "); write it as postgresql://user:password@host:port/database");
  }
  // The URI's own settings override these defaults (libpq: later keywords win, and the
  // expanded dbname comes last).
  const char* keys[] = {"connect_timeout", "fallback_application_name", "dbname", nullptr};
  const char* values[] = {"10", "phenoarm", uri.c_str(), nullptr};
  Connection c(PQconnectdbParams(keys, values, 1), lock_timeout_ms);
  if (!c.conn_) return makeError(ErrorCode::Io, "out of memory connecting to PostgreSQL");
  if (PQstatus(c.conn_) != CONNECTION_OK) {
    const std::string host = valueOr(*set, "host", valueOr(*set, "hostaddr", ""));
    const std::string where = host.empty() ? "the local socket" : "host " + host;
    return makeError(ErrorCode::Io,
                     "trait database " + displayName(uri) +
                         ": cannot connect to the PostgreSQL server at " + where + " port " +
                         valueOr(*set, "port", "5432") + " (" + firstLine(PQerrorMessage(c.conn_)) +
                         "); check that the server is running and reachable there, and the "
                         "trait database setting (host, port, user, password, database)");
  }
  PQsetNoticeProcessor(c.conn_, ignoreNotice, nullptr);
  if (auto st = c.configure(); !st) {
    return makeError(ErrorCode::Io,
                     "trait database " + displayName(uri) + ": " + st.error().message);
  }
  return Result<Connection>(std::move(c));
}

Connection::Connection(Connection&& other) noexcept
    : conn_(std::exchange(other.conn_, nullptr)), lock_timeout_ms_(other.lock_timeout_ms_) {}

Status Connection::configure() {
  if (PQsetClientEncoding(conn_, "UTF8") != 0)
    return makeError(ErrorCode::Io,
                     "could not select UTF-8 (" + firstLine(PQerrorMessage(conn_)) + ")");
  // extra_float_digits > 0: the server prints the shortest digits that read back exactly.
  Rows set =
      exec("SET extra_float_digits = 3; SET lock_timeout = " + std::to_string(lock_timeout_ms_));
  if (!set.ok())
    return makeError(ErrorCode::Io, "could not set up the session (" + set.error() + ")");
  return Ok{};
}

Rows Connection::exec(const std::string& sql, const std::vector<Param>& params) {
  if (params.empty()) return Rows(PQexec(conn_, sql.c_str()), PQerrorMessage(conn_));
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const Param& p : params) values.push_back(p ? p->c_str() : nullptr);
  PGresult* r = PQexecParams(conn_, sql.c_str(), static_cast<int>(values.size()), nullptr,
                             values.data(), nullptr, nullptr, 0);
  return Rows(r, PQerrorMessage(conn_));
}

bool Connection::reconnectIfLost() {
  if (!lost()) return true;
  PQreset(conn_);
  if (lost()) return false;
  PQsetNoticeProcessor(conn_, ignoreNotice, nullptr);
  return configure().ok();
}

Rows Transaction::begin(const char* sql) {
  Rows r = conn_.exec(sql);
  active_ = r.ok();
  return r;
}

bool Transaction::commit(std::string& error) {
  Rows r = conn_.exec("COMMIT");
  if (!r.ok()) {
    error = r.error();  // still active: the destructor rolls back
    return false;
  }
  active_ = false;
  if (r.command() == "COMMIT") return true;
  error = "the server rolled the transaction back";
  return false;
}

}  // namespace phenoarm::core::pg
