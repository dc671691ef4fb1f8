// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/leaf_probe_setup.h"

#include <algorithm>

#include "core/session.h"
#include "core/traits_io.h"

namespace phenoarm::devices {

using core::ErrorCode;
using core::makeError;

core::Result<LeafProbeSetup> setUpLeafProbe(const std::filesystem::path& session_dir, int leaf_index,
                                            const StationConfig& station,
                                            GripperProbeOptions options,
                                            const std::optional<core::Pose>& gripper_mounting) {
  auto manifest = core::readSessionManifest(session_dir);
  if (!manifest) return manifest.error();
  auto traits = core::readTraits(session_dir);
  if (!traits) {
    if (traits.error().code == ErrorCode::NotFound)
      return makeError(ErrorCode::InvalidInput,
                       session_dir.string() + " has no results/traits.json; process it first "
                       "('phenoarm-cli process " + session_dir.string() + "').");
    return traits.error();
  }
  const auto& leaves = traits->traits.leaves;
  const auto leaf = std::find_if(leaves.begin(), leaves.end(),
                                 [&](const core::LeafTraits& l) { return l.index == leaf_index; });
  if (leaf == leaves.end())
    return makeError(ErrorCode::InvalidInput,
                     "The session has no leaf " + std::to_string(leaf_index) + " (it has " +
                         std::to_string(leaves.size()) + " leaves; see results/traits.json).");
  LeafProbeSetup setup;
  setup.leaf_index = leaf_index;
  if (leaf->whorl)
    setup.warnings.push_back("Leaf " + std::to_string(leaf_index) +
                             " is the rolled whorl leaf; its surface normal is unreliable.");
  auto frame = leafTargetFrame(*leaf);
  if (!frame) return makeError(ErrorCode::InvalidInput, frame.error().message);
  setup.frame = *frame;

  options.T_flange_gripper = gripper_mounting.value_or(manifest->calibration.T_flange_gripper);
  if (options.T_flange_gripper.isApprox(core::Pose::Identity(), 1e-12))
    return makeError(
        ErrorCode::InvalidInput,
        "The gripper mounting T_flange_gripper is identity, i.e. not calibrated (the thesis "
        "gives no drawing value); measure the TCP offset and set \"gripper\" in a calibration "
        "file, then give that file.");
  options.keep_out = probeKeepOut(station, traits->traits);
  setup.options = options;
  return setup;
}

}  // namespace phenoarm::devices
