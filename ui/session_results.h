// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/result.h"
#include "core/traits_io.h"
#include "core/types.h"

namespace phenoarm::ui {

/// What processing left in a session's results/ folder, as the GUI shows it.
struct SessionResults {
  core::TraitsDocument traits;  ///< results/traits.json
  /// results/segmented.pcd (base frame, organ labels); empty when it is missing or unreadable.
  core::LabelledCloud segmented;
  /// Why the segmented cloud is empty (names the file and what to do); empty when it was read.
  std::string segmented_note;

  /// Whether there is a segmented cloud to show.
  bool hasSegmented() const { return !segmented.empty(); }
};

/// Reads `<session_dir>/results/`. No traits.json (the session was never processed) gives
/// std::nullopt. An unreadable or malformed traits.json is an error whose message names the
/// file and says to reprocess. A missing or unreadable segmented.pcd is not an error: the
/// traits still load and `segmented_note` says why the cloud is missing.
core::Result<std::optional<SessionResults>> loadSessionResults(const std::filesystem::path& session_dir);

}  // namespace phenoarm::ui
