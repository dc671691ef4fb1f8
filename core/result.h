// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace phenoarm::core {

/// Kind of an expected failure; the message carries the details.
enum class ErrorCode {
  InvalidInput,  ///< malformed file or argument
  NotFound,      ///< a file or item that should exist does not
  Io,            ///< the operating system refused a read or write
  Unsupported,   ///< valid but not handled (e.g. a newer schema version)
  Timeout,       ///< a device did not answer in time
  Device,        ///< a device answered with an error
  Cancelled,     ///< the user or caller cancelled the work
  /// A device answered with something its protocol does not allow (garbage, a truncated or
  /// unknown reply): a wrong service on the port, protocol settings or a line fault.
  Protocol,
};

/// An expected failure: what went wrong and what to do about it.
struct Error {
  ErrorCode code = ErrorCode::InvalidInput;
  std::string message;  ///< full sentence naming the file or device and the problem
};

/// A value or an Error. Expected failures are values; bugs are exceptions.
template <class T>
class Result {
 public:
  Result(T value) : data_(std::move(value)) {}           // NOLINT(google-explicit-constructor)
  Result(Error error) : data_(std::move(error)) {}       // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }

  /// The value; calling it on an error is a bug and throws std::bad_variant_access.
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  /// The error; calling it on a value is a bug and throws std::bad_variant_access.
  const Error& error() const { return std::get<Error>(data_); }

 private:
  std::variant<T, Error> data_;
};

/// Result of an operation that returns nothing on success.
struct Ok {};
using Status = Result<Ok>;

/// Shorthand for building an Error.
inline Error makeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace phenoarm::core
