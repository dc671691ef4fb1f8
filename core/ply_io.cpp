// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/ply_io.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<std::string> properties;  ///< scalar property names, in order
  bool has_list = false;
};

Error invalid(const fs::path& path, std::size_t line, const std::string& what) {
  return makeError(ErrorCode::InvalidInput,
                   "PLY file " + path.string() + ", line " + std::to_string(line) + ": " + what);
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

/// Parses a whole token as a finite double (strtod alone accepts trailing garbage).
bool parseFinite(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0' && errno == 0 && std::isfinite(value);
}

}  // namespace

Result<std::vector<Eigen::Vector3d>> readPlyVertices(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return makeError(ErrorCode::NotFound,
                     "PLY file " + path.string() + " does not exist; check the path");
  }
  std::ifstream in(path);
  if (!in)
    return makeError(ErrorCode::Io, "cannot open PLY file " + path.string() +
                                        " for reading; check its permissions");

  std::string line;
  std::size_t line_no = 0;
  const auto next = [&]() {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next() || tokens(line) != std::vector<std::string>{"ply"}) {
    return invalid(path, 1, "not a PLY file (the first line must be \"ply\")");
  }
  std::vector<PlyElement> elements;
  bool header_done = false;
  while (next()) {
    const std::vector<std::string> t = tokens(line);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      header_done = true;
      break;
    }
    if (t[0] == "format") {
      if (t.size() < 2 || t[1] != "ascii") {
        return makeError(ErrorCode::Unsupported,
                         "PLY file " + path.string() + " is in format \"" +
                             (t.size() > 1 ? t[1] : std::string()) +
                             "\"; only ascii is read: convert it (e.g. with CloudCompare)");
      }
    } else if (t[0] == "element") {
      double n = 0;
      if (t.size() != 3 || !parseFinite(t[2], n) || n < 0 || n != std::floor(n)) {
        return invalid(path, line_no,
                       "malformed element line \"" + line + "\" (want: element NAME COUNT)");
      }
      elements.push_back({t[1], static_cast<std::size_t>(n), {}, false});
    } else if (t[0] == "property") {
      if (elements.empty()) return invalid(path, line_no, "property before any element");
      if (t.size() >= 2 && t[1] == "list") {
        elements.back().has_list = true;
        elements.back().properties.push_back("");
      } else if (t.size() == 3) {
        elements.back().properties.push_back(t[2]);
      } else {
        return invalid(path, line_no,
                       "malformed property line \"" + line + "\" (want: property TYPE NAME)");
      }
    } else {
      return invalid(path, line_no, "unknown header line \"" + line + "\"");
    }
  }
  if (!header_done)
    return invalid(path, line_no,
                   "the header has no end_header line (truncated or not a PLY file)");

  std::vector<Eigen::Vector3d> points;
  for (const PlyElement& e : elements) {
    if (e.name != "vertex") {
      for (std::size_t k = 0; k < e.count; ++k) {
        if (!next())
          return invalid(path, line_no, "file ends inside element \"" + e.name + "\" (truncated)");
      }
      continue;
    }
    if (e.has_list)
      return invalid(path, line_no,
                     "the vertex element has a list property; only scalars are read");
    int col[3] = {-1, -1, -1};
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      for (int a = 0; a < 3; ++a) {
        if (e.properties[k] == std::string(1, static_cast<char>('x' + a)))
          col[a] = static_cast<int>(k);
      }
    }
    if (col[0] < 0 || col[1] < 0 || col[2] < 0) {
      return invalid(path, line_no, "the vertex element lacks an x, y or z property");
    }
    points.reserve(e.count);
    for (std::size_t k = 0; k < e.count; ++k) {
      if (!next()) {
        return invalid(path, line_no,
                       "file ends after " + std::to_string(k) + " of " + std::to_string(e.count) +
                           " vertices (truncated)");
      }
      const std::vector<std::string> t = tokens(line);
      if (t.size() < e.properties.size()) {
        return invalid(path, line_no,
                       "vertex line has " + std::to_string(t.size()) +
                           " values, the header declares " + std::to_string(e.properties.size()));
      }
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) {
        if (!parseFinite(t[static_cast<std::size_t>(col[a])], p[a])) {
          return invalid(path, line_no,
                         "\"" + t[static_cast<std::size_t>(col[a])] + "\" is not a finite number");
        }
      }
      points.push_back(p);
    }
    return points;
  }
  return invalid(path, line_no, "the header declares no vertex element");
}

}  // namespace phenoarm::core
