// SPDX-License-Identifier: GPL-3.0-or-later
// PCD v0.7 (https://pointclouds.org/documentation/tutorials/pcd_file_format.html) read and
// written directly rather than through pcl::PCDReader: that keeps PCL's templates out of this
// file, lets every malformed input become an error that names the file, and lets us accept
// only the float32/uint32 fields the session format defines. Only PCL's LZF codec is reused.
#include "core/pcd_io.h"

#include <pcl/io/lzf.h>

#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/file_io.h"

namespace phenoarm::core {

namespace fs = std::filesystem;

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "PCD binary data is read as little-endian");
static_assert(sizeof(TofPoint) == 5 * sizeof(float),
              "TofPoint must match the x y z amplitude confidence record");
static_assert(sizeof(LabelledPoint) == 16, "LabelledPoint must match the x y z label record");

namespace {

enum class DataKind { Ascii, Binary, BinaryCompressed };

struct PcdField {
  std::string name;
  char type = 'F';
  std::size_t size = 4;
  std::size_t count = 1;
  std::size_t offset = 0;  ///< bytes from the start of one point record
  std::size_t bytes() const { return size * count; }
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t points = 0;
  DataKind kind = DataKind::Binary;
  std::size_t point_size = 0;
  std::size_t data_start = 0;  ///< byte offset of the data section in the file
};

/// The point data of a file, decoded far enough that every field is a strided column.
struct PcdData {
  PcdHeader header;
  std::string file;                   ///< the whole file
  std::vector<std::uint8_t> decoded;  ///< ascii as records, or binary_compressed as columns
  const std::uint8_t* base = nullptr;
  bool columns = false;  ///< binary_compressed stores each field's values contiguously
};

struct Column {
  const std::uint8_t* base = nullptr;
  std::size_t stride = 0;
};

/// A field the caller wants: name and type; all session-format fields have size 4, count 1.
struct Wanted {
  const char* name;
  char type;
};

Error bad(const fs::path& path, const std::string& problem) {
  return makeError(ErrorCode::InvalidInput, path.string() + ": " + problem);
}

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n\v\f";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

std::vector<std::string_view> splitWords(std::string_view s) {
  std::vector<std::string_view> out;
  const char* ws = " \t\r\n\v\f";
  for (std::size_t b = s.find_first_not_of(ws); b != std::string_view::npos;
       b = s.find_first_not_of(ws, b)) {
    const std::size_t e = s.find_first_of(ws, b);
    out.push_back(s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) break;
    b = e;
  }
  return out;
}

/// Header text quoted for an error message: short and printable even for a binary file.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (std::size_t i = 0; i < s.size() && i < 40; ++i)
    out += (s[i] >= 32 && s[i] < 127) ? s[i] : '?';
  if (s.size() > 40) out += "...";
  return out + "\"";
}

template <class T>
bool parseNumber(std::string_view s, T& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

// One header keyword with its arguments; fills `h`, returns an empty string or the problem.
std::string applyHeaderLine(std::string_view key, const std::vector<std::string_view>& args,
                            PcdHeader& h, std::vector<std::size_t>& sizes, std::string& types,
                            std::vector<std::size_t>& counts, bool& have_points) {
  const auto unsignedArg = [&](auto& out) -> std::string {
    if (args.size() != 1 || !parseNumber(args[0], out))
      return std::string(key) + " needs one unsigned number";
    return {};
  };
  if (key == "VERSION") {
    if (args.size() != 1 || (args[0] != "0.7" && args[0] != ".7"))
      return "only PCD VERSION 0.7 is supported";
  } else if (key == "FIELDS") {
    if (args.empty()) return "FIELDS lists no field";
    for (const auto a : args) {
      for (const PcdField& f : h.fields) {
        if (f.name == a) return "field '" + std::string(a) + "' appears twice in FIELDS";
      }
      h.fields.push_back(PcdField{std::string(a)});
    }
  } else if (key == "SIZE" || key == "COUNT") {
    auto& list = key == "SIZE" ? sizes : counts;
    for (const auto a : args) {
      std::size_t v = 0;
      if (!parseNumber(a, v) || v == 0)
        return std::string(key) + " value " + quote(a) + " is not a positive number";
      list.push_back(v);
    }
  } else if (key == "TYPE") {
    for (const auto a : args) {
      if (a != "F" && a != "U" && a != "I") return "TYPE value " + quote(a) + " is not F, U or I";
      types += a[0];
    }
  } else if (key == "WIDTH") {
    return unsignedArg(h.width);
  } else if (key == "HEIGHT") {
    return unsignedArg(h.height);
  } else if (key == "POINTS") {
    have_points = true;
    return unsignedArg(h.points);
  } else if (key == "VIEWPOINT") {
    double v = 0;
    if (args.size() != 7) return "VIEWPOINT needs 7 numbers";
    for (const auto a : args) {
      if (!parseNumber(a, v)) return "VIEWPOINT value " + quote(a) + " is not a number";
    }
  } else {
    return "unexpected header line starting " + quote(key) + " (not a PCD v0.7 file?)";
  }
  return {};
}

Result<PcdHeader> parseHeader(const std::string& file, const fs::path& path) {
  PcdHeader h;
  std::vector<std::size_t> sizes;
  std::vector<std::size_t> counts;
  std::string types;
  bool have_width = false;
  bool have_height = false;
  bool have_points = false;
  bool have_data = false;
  std::size_t line_no = 0;
  for (std::size_t pos = 0; !have_data;) {
    if (pos >= file.size()) return bad(path, "header ends without a DATA line (not a PCD file?)");
    const std::size_t eol = file.find('\n', pos);
    const std::size_t next = eol == std::string::npos ? file.size() : eol + 1;
    const std::string_view line = trim(std::string_view(file).substr(pos, next - pos));
    pos = next;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> words = splitWords(line);
    const std::string_view key = words.front();
    const std::vector<std::string_view> args(words.begin() + 1, words.end());
    if (key == "DATA") {
      if (args.size() != 1)
        return bad(path, "line " + std::to_string(line_no) + ": DATA needs one kind");
      if (args[0] == "ascii") {
        h.kind = DataKind::Ascii;
      } else if (args[0] == "binary") {
        h.kind = DataKind::Binary;
      } else if (args[0] == "binary_compressed") {
        h.kind = DataKind::BinaryCompressed;
      } else {
        return bad(path, "unknown DATA kind " + quote(args[0]) +
                             "; expected ascii, binary or binary_compressed");
      }
      h.data_start = pos;
      have_data = true;
      continue;
    }
    have_width = have_width || key == "WIDTH";
    have_height = have_height || key == "HEIGHT";
    const std::string problem = applyHeaderLine(key, args, h, sizes, types, counts, have_points);
    if (!problem.empty())
      return bad(path, "header line " + std::to_string(line_no) + ": " + problem);
  }

  const std::size_t n = h.fields.size();
  if (n == 0) return bad(path, "header has no FIELDS line");
  if (counts.empty()) counts.assign(n, 1);
  if (sizes.size() != n || types.size() != n || counts.size() != n) {
    return bad(path, "FIELDS lists " + std::to_string(n) + " fields but SIZE has " +
                         std::to_string(sizes.size()) + ", TYPE " + std::to_string(types.size()) +
                         " and COUNT " + std::to_string(counts.size()));
  }
  if (!have_width || !have_height) return bad(path, "header lacks WIDTH or HEIGHT");
  const std::uint64_t wh = std::uint64_t{h.width} * h.height;
  if (!have_points) h.points = wh;
  if (wh != h.points) {
    return bad(path, "WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) +
                         " = " + std::to_string(wh) + " but POINTS is " + std::to_string(h.points));
  }
  for (std::size_t i = 0; i < n; ++i) {
    PcdField& f = h.fields[i];
    f.type = types[i];
    f.size = sizes[i];
    f.count = counts[i];
    const bool size_ok = f.type == 'F' ? (f.size == 4 || f.size == 8)
                                       : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!size_ok) {
      return bad(path, "field '" + f.name + "' has TYPE " + f.type + " with impossible SIZE " +
                           std::to_string(f.size));
    }
    f.offset = h.point_size;
    h.point_size += f.bytes();
  }
  // Far beyond any sensor; keeps the size arithmetic below free of overflow.
  constexpr std::uint64_t kMaxDataBytes = std::uint64_t{1} << 40;
  if (h.points > kMaxDataBytes / h.point_size) {
    return bad(path, "POINTS " + std::to_string(h.points) + " is implausibly large");
  }
  return h;
}

// Writes one ascii value into a binary record, in the field's own type and size.
bool storeAscii(std::string_view token, const PcdField& f, std::uint8_t* dst) {
  if (f.type == 'F' && f.size == 4) {
    float v = 0;
    if (!parseNumber(token, v)) return false;
    std::memcpy(dst, &v, 4);
  } else if (f.type == 'F') {
    double v = 0;
    if (!parseNumber(token, v)) return false;
    std::memcpy(dst, &v, 8);
  } else if (f.type == 'U') {
    std::uint64_t v = 0;
    if (!parseNumber(token, v) || (f.size < 8 && v >> (8 * f.size) != 0)) return false;
    std::memcpy(dst, &v, f.size);  // little-endian: the low bytes come first
  } else {
    std::int64_t v = 0;
    if (!parseNumber(token, v)) return false;
    const std::int64_t lim = f.size < 8 ? std::int64_t{1} << (8 * f.size - 1) : 0;
    if (f.size < 8 && (v < -lim || v >= lim)) return false;
    std::memcpy(dst, &v, f.size);
  }
  return true;
}

Status decodeAscii(PcdData& d, const fs::path& path) {
  const PcdHeader& h = d.header;
  std::size_t values_per_point = 0;
  for (const PcdField& f : h.fields) values_per_point += f.count;
  const std::string_view text = std::string_view(d.file).substr(h.data_start);
  // Each value takes at least two characters; checked first so a lying POINTS cannot make us
  // allocate gigabytes.
  if (text.size() + 1 < h.points * values_per_point * 2) {
    return bad(path, "DATA ascii is too short for POINTS " + std::to_string(h.points) +
                         " (too few lines)");
  }
  d.decoded.assign(h.points * h.point_size, 0);
  std::size_t pos = 0;
  std::size_t line_no = 0;
  const auto nextLine = [&](std::string_view& line) {
    while (pos < text.size()) {
      const std::size_t eol = text.find('\n', pos);
      const std::size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
      line = trim(text.substr(pos, next - pos));
      pos = next;
      ++line_no;
      if (!line.empty()) return true;
    }
    return false;
  };
  std::string_view line;
  for (std::size_t i = 0; i < h.points; ++i) {
    if (!nextLine(line)) {
      return bad(path, "DATA ascii has " + std::to_string(i) + " data lines, POINTS says " +
                           std::to_string(h.points));
    }
    const std::vector<std::string_view> tokens = splitWords(line);
    const std::string where = "data line " + std::to_string(line_no) + ": ";
    if (tokens.size() != values_per_point) {
      return bad(path, where + "expected " + std::to_string(values_per_point) + " values, found " +
                           std::to_string(tokens.size()));
    }
    std::size_t t = 0;
    for (const PcdField& f : h.fields) {
      for (std::size_t k = 0; k < f.count; ++k, ++t) {
        if (!storeAscii(tokens[t], f,
                        d.decoded.data() + i * h.point_size + f.offset + k * f.size)) {
          return bad(path, where + "field '" + f.name + "' value " + quote(tokens[t]) +
                               " is not a valid " + f.type + std::to_string(f.size) + " number");
        }
      }
    }
  }
  if (nextLine(line))
    return bad(path, "DATA ascii has more data lines than POINTS " + std::to_string(h.points));
  d.base = d.decoded.data();
  return Ok{};
}

Status decodeCompressed(PcdData& d, const fs::path& path) {
  const PcdHeader& h = d.header;
  const std::size_t available = d.file.size() - h.data_start;
  const std::uint8_t* src = reinterpret_cast<const std::uint8_t*>(d.file.data()) + h.data_start;
  if (available < 8) return bad(path, "binary_compressed data truncated: no size words");
  std::uint32_t compressed = 0;
  std::uint32_t uncompressed = 0;
  std::memcpy(&compressed, src, 4);
  std::memcpy(&uncompressed, src + 4, 4);
  const std::size_t need = h.points * h.point_size;
  if (uncompressed != need) {
    return bad(path, "binary_compressed uncompressed size " + std::to_string(uncompressed) +
                         " does not match POINTS x point size = " + std::to_string(need));
  }
  if (available - 8 < compressed) {
    return bad(path, "binary_compressed data truncated: " + std::to_string(compressed) +
                         " bytes announced, " + std::to_string(available - 8) + " present");
  }
  d.decoded.assign(need, 0);
  if (need > 0 && pcl::lzfDecompress(src + 8, compressed, d.decoded.data(), uncompressed) != need) {
    return bad(path, "binary_compressed data is corrupt (LZF decompression failed)");
  }
  d.base = d.decoded.data();
  d.columns = true;
  return Ok{};
}

Result<PcdData> readPcd(const fs::path& path) {
  Result<std::string> file = readWholeFile(path);
  if (!file) return file.error();
  Result<PcdHeader> header = parseHeader(*file, path);
  if (!header) return header.error();
  PcdData d;
  d.header = std::move(*header);
  d.file = std::move(*file);
  const PcdHeader& h = d.header;
  Status status = Ok{};
  switch (h.kind) {
    case DataKind::Binary: {
      const std::size_t need = h.points * h.point_size;
      const std::size_t available = d.file.size() - h.data_start;
      if (available < need) {
        return bad(path, "DATA binary truncated: " + std::to_string(h.points) + " points of " +
                             std::to_string(h.point_size) + " bytes need " + std::to_string(need) +
                             " bytes, file has " + std::to_string(available));
      }
      d.base = reinterpret_cast<const std::uint8_t*>(d.file.data()) + h.data_start;
      break;
    }
    case DataKind::BinaryCompressed:
      status = decodeCompressed(d, path);
      break;
    case DataKind::Ascii:
      status = decodeAscii(d, path);
      break;
  }
  if (!status) return status.error();
  return d;
}

std::string fieldList(const PcdHeader& h) {
  std::string s;
  for (const PcdField& f : h.fields) s += (s.empty() ? "" : " ") + f.name;
  return s;
}

/// Index of field `w` in the file, -1 when absent; an error when present with the wrong type,
/// or absent although required.
Result<int> findField(const PcdData& d, const fs::path& path, const Wanted& w, bool required) {
  const auto& fields = d.header.fields;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const PcdField& f = fields[i];
    if (f.name != w.name) continue;
    if (f.type != w.type || f.size != 4 || f.count != 1) {
      return bad(path, "field '" + f.name + "' is TYPE " + f.type + " SIZE " +
                           std::to_string(f.size) + " COUNT " + std::to_string(f.count) +
                           "; expected " + w.type + " 4 COUNT 1 (" +
                           (w.type == 'F' ? "float32" : "uint32") + ")");
    }
    return static_cast<int>(i);
  }
  if (required) {
    return bad(path,
               std::string("field '") + w.name + "' missing (FIELDS " + fieldList(d.header) + ")");
  }
  return -1;
}

/// Field indices for `wanted`, in order, -1 for absent optional fields (those after `required`).
Result<std::vector<int>> findFields(const PcdData& d, const fs::path& path,
                                    const std::vector<Wanted>& wanted, std::size_t required) {
  std::vector<int> idx;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    Result<int> r = findField(d, path, wanted[i], i < required);
    if (!r) return r.error();
    idx.push_back(*r);
  }
  return idx;
}

/// True when the file's point records are exactly `wanted`, so they can be copied in one go.
bool recordsMatch(const PcdData& d, const std::vector<int>& idx) {
  if (d.columns || idx.size() != d.header.fields.size()) return false;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (idx[i] != static_cast<int>(i)) return false;
  }
  return true;
}

Column column(const PcdData& d, int field) {
  const PcdField& f = d.header.fields[static_cast<std::size_t>(field)];
  if (d.columns) return {d.base + d.header.points * f.offset, f.bytes()};
  return {d.base + f.offset, d.header.point_size};
}

/// Copies the 4-byte values of one field into a strided destination (e.g. &points[0].z).
void copyColumn(const Column& src, std::size_t n, void* dst_first, std::size_t dst_stride) {
  auto* dst = static_cast<std::uint8_t*>(dst_first);
  for (std::size_t i = 0; i < n; ++i)
    std::memcpy(dst + i * dst_stride, src.base + i * src.stride, 4);
}

std::string headerText(const std::string& fields, const std::string& sizes,
                       const std::string& types, const std::string& counts, std::uint32_t width,
                       std::uint32_t height, std::size_t points) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\nWIDTH " + std::to_string(width) +
         "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA binary\n";
}

Status checkLayout(const fs::path& path, std::uint32_t width, std::uint32_t height,
                   std::size_t points) {
  if (std::uint64_t{width} * height != points) {
    return bad(path, "not written: width " + std::to_string(width) + " x height " +
                         std::to_string(height) + " does not match " + std::to_string(points) +
                         " points");
  }
  return Ok{};
}

void appendBytes(std::string& out, const void* data, std::size_t n) {
  if (n > 0) out.append(static_cast<const char*>(data), n);
}

}  // namespace

Result<Cloud> readViewPcd(const fs::path& path) {
  Result<PcdData> data = readPcd(path);
  if (!data) return data.error();
  const PcdData& d = *data;
  Result<std::vector<int>> idx = findFields(
      d, path, {{"x", 'F'}, {"y", 'F'}, {"z", 'F'}, {"amplitude", 'F'}, {"confidence", 'F'}}, 3);
  if (!idx) return idx.error();
  Cloud cloud;
  cloud.width = d.header.width;
  cloud.height = d.header.height;
  const std::size_t n = d.header.points;
  cloud.points.resize(n);
  if (n == 0) return cloud;
  if (recordsMatch(d, *idx)) {
    std::memcpy(cloud.points.data(), d.base, n * sizeof(TofPoint));
    return cloud;
  }
  const int amplitude = (*idx)[3];
  const int confidence = (*idx)[4];
  cloud.has_amplitude = amplitude >= 0;
  TofPoint& p0 = cloud.points.front();
  copyColumn(column(d, (*idx)[0]), n, &p0.x, sizeof(TofPoint));
  copyColumn(column(d, (*idx)[1]), n, &p0.y, sizeof(TofPoint));
  copyColumn(column(d, (*idx)[2]), n, &p0.z, sizeof(TofPoint));
  if (amplitude >= 0) copyColumn(column(d, amplitude), n, &p0.amplitude, sizeof(TofPoint));
  if (confidence >= 0) {
    copyColumn(column(d, confidence), n, &p0.confidence, sizeof(TofPoint));
  } else {
    for (TofPoint& p : cloud.points) p.confidence = 1.0f;
  }
  return cloud;
}

Status writeViewPcd(const fs::path& path, const Cloud& cloud) {
  if (auto st = checkLayout(path, cloud.width, cloud.height, cloud.points.size()); !st) return st;
  const std::size_t n = cloud.points.size();
  std::string out;
  if (cloud.has_amplitude || cloud.isOrganised()) {
    out = headerText("x y z amplitude confidence", "4 4 4 4 4", "F F F F F", "1 1 1 1 1",
                     cloud.width, cloud.height, n);
    appendBytes(out, cloud.points.data(), n * sizeof(TofPoint));
  } else {
    out = headerText("x y z", "4 4 4", "F F F", "1 1 1", cloud.width, cloud.height, n);
    const std::size_t start = out.size();
    out.resize(start + n * 12);
    for (std::size_t i = 0; i < n; ++i) std::memcpy(&out[start + i * 12], &cloud.points[i].x, 12);
  }
  return writeFileAtomically(path, out);
}

Result<LabelImage> readLabelPcd(const fs::path& path) {
  Result<PcdData> data = readPcd(path);
  if (!data) return data.error();
  const PcdData& d = *data;
  Result<int> idx = findField(d, path, {"label", 'U'}, true);
  if (!idx) return idx.error();
  LabelImage image;
  image.width = d.header.width;
  image.height = d.header.height;
  image.labels.resize(d.header.points);
  if (!image.labels.empty())
    copyColumn(column(d, *idx), image.labels.size(), image.labels.data(), 4);
  return image;
}

Status writeLabelPcd(const fs::path& path, const LabelImage& labels) {
  if (auto st = checkLayout(path, labels.width, labels.height, labels.labels.size()); !st)
    return st;
  std::string out =
      headerText("label", "4", "U", "1", labels.width, labels.height, labels.labels.size());
  appendBytes(out, labels.labels.data(), labels.labels.size() * 4);
  return writeFileAtomically(path, out);
}

Result<LabelledCloud> readLabelledCloudPcd(const fs::path& path) {
  Result<PcdData> data = readPcd(path);
  if (!data) return data.error();
  const PcdData& d = *data;
  Result<std::vector<int>> idx =
      findFields(d, path, {{"x", 'F'}, {"y", 'F'}, {"z", 'F'}, {"label", 'U'}}, 4);
  if (!idx) return idx.error();
  const std::size_t n = d.header.points;
  LabelledCloud cloud(n);
  if (n == 0) return cloud;
  if (recordsMatch(d, *idx)) {
    std::memcpy(cloud.data(), d.base, n * sizeof(LabelledPoint));
    return cloud;
  }
  LabelledPoint& p0 = cloud.front();
  copyColumn(column(d, (*idx)[0]), n, &p0.x, sizeof(LabelledPoint));
  copyColumn(column(d, (*idx)[1]), n, &p0.y, sizeof(LabelledPoint));
  copyColumn(column(d, (*idx)[2]), n, &p0.z, sizeof(LabelledPoint));
  copyColumn(column(d, (*idx)[3]), n, &p0.label, sizeof(LabelledPoint));
  return cloud;
}

Status writeLabelledCloudPcd(const fs::path& path, const LabelledCloud& cloud) {
  const auto n = static_cast<std::uint32_t>(cloud.size());
  std::string out = headerText("x y z label", "4 4 4 4", "F F F U", "1 1 1 1", n, 1, cloud.size());
  appendBytes(out, cloud.data(), cloud.size() * sizeof(LabelledPoint));
  return writeFileAtomically(path, out);
}

}  // namespace phenoarm::core
