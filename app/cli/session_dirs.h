// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/result.h"

namespace phenoarm::app {

/// The session folders named on a command line: a folder holding session.json is a session;
/// any other folder stands for the sessions directly inside it (sorted by name). Fails when
/// an argument is neither, naming it.
core::Result<std::vector<std::filesystem::path>> expandSessionDirs(const std::vector<std::string>& args);

}  // namespace phenoarm::app
