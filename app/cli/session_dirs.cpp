// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/session_dirs.h"

#include <algorithm>

namespace phenoarm::app {
namespace fs = std::filesystem;

core::Result<std::vector<fs::path>> expandSessionDirs(const std::vector<std::string>& args) {
  std::vector<fs::path> sessions;
  for (const std::string& arg : args) {
    const fs::path dir(arg);
    std::error_code ec;
    if (fs::is_regular_file(dir / "session.json", ec)) {
      sessions.push_back(dir);
      continue;
    }
    if (!fs::is_directory(dir, ec)) {
      return core::makeError(core::ErrorCode::NotFound, arg + ": no such folder");
    }
    std::vector<fs::path> inside;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
      if (fs::is_regular_file(entry.path() / "session.json", ec)) inside.push_back(entry.path());
    }
    if (inside.empty()) {
      return core::makeError(core::ErrorCode::NotFound,
                             arg + ": neither a session (no session.json) nor a folder of sessions");
    }
    std::sort(inside.begin(), inside.end());
    sessions.insert(sessions.end(), inside.begin(), inside.end());
  }
  return sessions;
}

}  // namespace phenoarm::app
