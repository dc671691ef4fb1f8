// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/file_io.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

namespace phenoarm::core {

namespace fs = std::filesystem;

Result<std::string> readWholeFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    return makeError(ErrorCode::NotFound, path.string() + ": file not found; check the path");
  }
  if (!fs::is_regular_file(status)) {
    return makeError(ErrorCode::Io, path.string() + ": not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return makeError(ErrorCode::Io, path.string() + ": cannot open for reading; check permissions");
  const auto size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::Io, path.string() + ": cannot read size: " + ec.message());
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    return makeError(ErrorCode::Io, path.string() + ": read failed (file changed while reading?)");
  }
  return bytes;
}

Status writeFileAtomically(const fs::path& path, std::string_view bytes) {
  std::error_code ec;
  const fs::path dir = path.parent_path();
  if (!dir.empty()) {
    fs::create_directories(dir, ec);
    if (ec)
      return makeError(ErrorCode::Io, "cannot create folder " + dir.string() + ": " + ec.message());
  }
  // Unique per process and call, so concurrent writers of the same target never share a
  // temporary file; the last rename wins, and each rename installs a complete file.
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return makeError(ErrorCode::Io,
                       "cannot create " + tmp.string() + "; check that the folder is writable");
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return makeError(ErrorCode::Io, "cannot write " + path.string() + " (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    return makeError(ErrorCode::Io, "cannot replace " + path.string() + ": " + why);
  }
  return Ok{};
}

}  // namespace phenoarm::core
