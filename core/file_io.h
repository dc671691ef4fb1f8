// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "core/result.h"

namespace phenoarm::core {

/// Reads a whole file into memory (bytes, unchanged). Fails with NotFound naming the file when
/// it does not exist, and with Io when it exists but cannot be read (a folder, no permission).
Result<std::string> readWholeFile(const std::filesystem::path& path);

/// Writes `bytes` to `path` atomically: into a temporary file in the same folder, then renamed
/// over `path`, so readers see either the old file or the complete new one, never half a file.
/// Creates missing parent folders. Fails with Io naming the file; no temporary file is left
/// behind on failure. No fsync: survives a crash of the program, not necessarily a power cut.
Status writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace phenoarm::core
