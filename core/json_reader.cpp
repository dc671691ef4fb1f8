// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/json_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/pose.h"

namespace phenoarm::core {

using nlohmann::json;

namespace {

std::string typeName(const json& v) {
  return v.type_name();
}

}  // namespace

void JsonReader::fail(const std::string& path, const std::string& problem, ErrorCode code) {
  if (error_) return;
  error_ = makeError(code, origin_ + ": " + (path.empty() ? "" : path + ": ") + problem);
}

std::optional<json> JsonReader::parse(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; keep line, column and cause.
    std::string what = e.what();
    const std::size_t close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      what.erase(0, close + 2);
    fail("", "malformed JSON: " + what + " (byte " + std::to_string(e.byte) +
                 "); fix the file or restore it from a backup");
    return std::nullopt;
  }
}

void JsonReader::checkSchema(const json& doc, const std::string& family) {
  if (!doc.is_object())
    return fail("", "the top level must be a JSON object, found " + typeName(doc));
  const json* s = member(doc, "", "schema", true);
  if (!s) return;
  if (!s->is_string()) return fail("schema", "expected a string like \"" + family + "/1\"");
  const std::string schema = s->get<std::string>();
  const std::string prefix = family + "/";
  const std::string version =
      schema.rfind(prefix, 0) == 0 ? schema.substr(prefix.size()) : std::string();
  const bool digits = !version.empty() && version.size() < 6 &&
                      version.find_first_not_of("0123456789") == std::string::npos;
  if (digits && std::stoi(version) == 1) return;
  if (digits && std::stoi(version) > 1) {
    return fail("schema",
                "\"" + schema +
                    "\" was written by a newer phenoarm; update phenoarm to read it (this "
                    "version reads " +
                    prefix + "1)",
                ErrorCode::Unsupported);
  }
  fail("schema", "unknown schema \"" + schema + "\", expected \"" + prefix + "1\"");
}

const json* JsonReader::member(const json& obj, const std::string& path, const char* key,
                               bool required) {
  const auto it = obj.is_object() ? obj.find(key) : obj.end();
  if (it == obj.end() || it->is_null()) {
    if (required) fail(join(path, key), "missing");
    return nullptr;
  }
  return &*it;
}

const json& JsonReader::object(const json& obj, const std::string& path, const char* key,
                               bool required) {
  static const json kEmpty = json::object();
  const json* v = member(obj, path, key, required);
  if (!v) return kEmpty;
  if (!v->is_object()) {
    fail(join(path, key), "expected an object, found " + typeName(*v));
    return kEmpty;
  }
  return *v;
}

const json& JsonReader::array(const json& obj, const std::string& path, const char* key,
                              bool required) {
  static const json kEmpty = json::array();
  const json* v = member(obj, path, key, required);
  if (!v) return kEmpty;
  if (!v->is_array()) {
    fail(join(path, key), "expected an array, found " + typeName(*v));
    return kEmpty;
  }
  return *v;
}

std::string JsonReader::string(const json& obj, const std::string& path, const char* key,
                               bool required) {
  const json* v = member(obj, path, key, required);
  if (!v) return {};
  if (!v->is_string()) {
    fail(join(path, key), "expected a string, found " + typeName(*v));
    return {};
  }
  return v->get<std::string>();
}

double JsonReader::number(const json& obj, const std::string& path, const char* key,
                          bool required) {
  const json* v = member(obj, path, key, required);
  if (!v) return 0.0;
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    fail(join(path, key), "expected a number, found " + typeName(*v));
    return 0.0;
  }
  return v->get<double>();
}

std::optional<int> JsonReader::integer(const json& obj, const std::string& path, const char* key,
                                       bool required) {
  const json* v = member(obj, path, key, required);
  if (!v) return std::nullopt;
  const double d = v->is_number() ? v->get<double>() : 0.5;
  if (!v->is_number() || d != std::floor(d) || std::fabs(d) > std::numeric_limits<int>::max()) {
    fail(join(path, key),
         "expected a whole number, found " + (v->is_number() ? v->dump() : typeName(*v)));
    return std::nullopt;
  }
  return static_cast<int>(d);
}

std::optional<bool> JsonReader::boolean(const json& obj, const std::string& path, const char* key) {
  const json* v = member(obj, path, key);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) {
    fail(join(path, key), "expected true, false or null, found " + typeName(*v));
    return std::nullopt;
  }
  return v->get<bool>();
}

std::vector<double> JsonReader::numbers(const json& obj, const std::string& path, const char* key) {
  const json& a = array(obj, path, key);
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>())) {
      fail(at(join(path, key), i), "expected a number, found " + typeName(a[i]));
      return {};
    }
    out.push_back(a[i].get<double>());
  }
  return out;
}

Eigen::Vector3d JsonReader::toVector3(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 3 ||
      !std::all_of(value.begin(), value.end(), [](const json& e) { return e.is_number(); })) {
    fail(path, "expected [x, y, z] (3 numbers), found " + value.dump().substr(0, 60));
    return Eigen::Vector3d::Zero();
  }
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

Eigen::Vector3d JsonReader::vector3(const json& obj, const std::string& path, const char* key,
                                    bool required) {
  const json* v = member(obj, path, key, required);
  return v ? toVector3(*v, join(path, key)) : Eigen::Vector3d::Zero();
}

Pose JsonReader::pose(const json& obj, const std::string& path, const char* key, bool required) {
  const json* v = member(obj, path, key, required);
  if (!v) return Pose::Identity();
  const std::string where = join(path, key);
  if (!v->is_array() || v->size() != 16 ||
      !std::all_of(v->begin(), v->end(), [](const json& e) { return e.is_number(); })) {
    fail(where, "expected 16 numbers (4x4 matrix, row-major), found " + v->dump().substr(0, 60));
    return Pose::Identity();
  }
  std::array<double, 16> m{};
  for (std::size_t i = 0; i < 16; ++i) m[i] = (*v)[i].get<double>();
  Result<Pose> T = poseFromRowMajor(m);
  if (!T) {
    fail(where, T.error().message);
    return Pose::Identity();
  }
  return *T;
}

json JsonReader::unknownKeys(const json& obj, std::initializer_list<const char*> known) {
  json out = json::object();
  if (!obj.is_object()) return out;
  for (const auto& [key, value] : obj.items()) {
    const bool is_known =
        std::any_of(known.begin(), known.end(), [&k = key](const char* name) { return k == name; });
    if (!is_known) out[key] = value;
  }
  return out;
}

std::string JsonReader::join(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

std::string JsonReader::at(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

nlohmann::ordered_json poseToJson(const Pose& T) {
  const std::array<double, 16> m = poseToRowMajor(T);
  return nlohmann::ordered_json(m);
}

nlohmann::ordered_json vector3ToJson(const Eigen::Vector3d& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

}  // namespace phenoarm::core
