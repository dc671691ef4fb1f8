// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.h"
#include "core/types.h"

namespace phenoarm::core {

/// Reads typed fields out of a JSON document for the manifest parsers (session.json,
/// truth.json), remembering the first problem with its JSON path ("views[1].T_base_flange"),
/// so a parser can read every field in turn and check once at the end. After a problem every
/// accessor still returns a harmless default. Not thread-safe; one reader per parse.
class JsonReader {
 public:
  /// `origin` names the file in messages, e.g. "/data/s1/session.json".
  explicit JsonReader(std::string origin) : origin_(std::move(origin)) {}

  /// True while no problem has been recorded.
  bool ok() const { return !error_.has_value(); }
  /// The first problem, "<origin>: <path>: <problem>"; only valid when !ok().
  const Error& error() const { return *error_; }
  /// Records a problem at JSON path `path` (empty for the top level) unless one is recorded.
  void fail(const std::string& path, const std::string& problem,
            ErrorCode code = ErrorCode::InvalidInput);

  /// Parses `text`; on malformed JSON records the parser's message (line, column, byte).
  std::optional<nlohmann::json> parse(const std::string& text);
  /// Checks that `doc` is an object whose "schema" is "<family>/1"; a higher version is
  /// Unsupported ("written by a newer phenoarm; update"), anything else InvalidInput.
  void checkSchema(const nlohmann::json& doc, const std::string& family);

  /// Member `key` of `obj`, nullptr when absent or null (a problem when `required`).
  const nlohmann::json* member(const nlohmann::json& obj, const std::string& path, const char* key,
                               bool required = false);
  /// Member `key` as an object; an empty object when absent.
  const nlohmann::json& object(const nlohmann::json& obj, const std::string& path, const char* key,
                               bool required = false);
  /// Member `key` as an array; an empty array when absent.
  const nlohmann::json& array(const nlohmann::json& obj, const std::string& path, const char* key,
                              bool required = false);
  /// Member `key` as a string; "" when absent.
  std::string string(const nlohmann::json& obj, const std::string& path, const char* key,
                     bool required = false);
  /// Member `key` as a finite number; 0 when absent.
  double number(const nlohmann::json& obj, const std::string& path, const char* key,
                bool required = false);
  /// Member `key` as an int (a whole number in range); nullopt when absent or null.
  std::optional<int> integer(const nlohmann::json& obj, const std::string& path, const char* key,
                             bool required = false);
  /// Member `key` as a bool; nullopt when absent or null.
  std::optional<bool> boolean(const nlohmann::json& obj, const std::string& path, const char* key);
  /// Member `key` as an array of finite numbers; empty when absent.
  std::vector<double> numbers(const nlohmann::json& obj, const std::string& path, const char* key);
  /// Member `key` as [x, y, z]; zero when absent.
  Eigen::Vector3d vector3(const nlohmann::json& obj, const std::string& path, const char* key,
                          bool required = false);
  /// Member `key` as 16 row-major numbers of a rigid transform; identity when absent.
  Pose pose(const nlohmann::json& obj, const std::string& path, const char* key,
            bool required = false);

  /// `value` (at `path`) as [x, y, z] of finite numbers.
  Eigen::Vector3d toVector3(const nlohmann::json& value, const std::string& path);

  /// The members of `obj` whose keys are not in `known`, for writing back unchanged.
  static nlohmann::json unknownKeys(const nlohmann::json& obj,
                                    std::initializer_list<const char*> known);
  /// "path.key", or "key" at the top level.
  static std::string join(const std::string& path, const char* key);
  /// "path[index]".
  static std::string at(const std::string& path, std::size_t index);

 private:
  std::string origin_;
  std::optional<Error> error_;
};

/// 16 row-major numbers of a transform, for writing JSON.
nlohmann::ordered_json poseToJson(const Pose& T);
/// [x, y, z], for writing JSON.
nlohmann::ordered_json vector3ToJson(const Eigen::Vector3d& v);

}  // namespace phenoarm::core
