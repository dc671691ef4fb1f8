// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/plant_traits.h"
#include "core/result.h"
#include "devices/acquisition/gripper_probe.h"
#include "devices/acquisition/leaf_target_frame.h"
#include "devices/acquisition/station_config.h"

/// What probing one leaf of a processed session needs before the arm is touched: the leaf's
/// centre frame, the gripper mounting and the keep-out, checked (the CLI's probe and the
/// GUI's Gripping share it).
namespace phenoarm::devices {

struct LeafProbeSetup {
  int leaf_index = 0;
  LeafTargetFrame frame;
  /// The caller's options with the session's (or the given) gripper mounting and
  /// probeKeepOut(station, traits) filled in.
  GripperProbeOptions options;
  std::vector<std::string> warnings;  ///< e.g. the rolled whorl leaf's unreliable normal
};

/// Reads `<session_dir>`'s session.json and results/traits.json and sets up probing leaf
/// `leaf_index` at `station`: T_flange_gripper is `gripper_mounting` when given, else the
/// session's. InvalidInput (saying what to do) for an unprocessed session, no such leaf, a leaf
/// without a centre frame, or an identity (uncalibrated) gripper mounting; NotFound or
/// InvalidInput as the readers for a missing or malformed file.
core::Result<LeafProbeSetup> setUpLeafProbe(const std::filesystem::path& session_dir, int leaf_index,
                                            const StationConfig& station,
                                            GripperProbeOptions options,
                                            const std::optional<core::Pose>& gripper_mounting = {});

}  // namespace phenoarm::devices
