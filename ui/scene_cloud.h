// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/session.h"
#include "core/types.h"

namespace phenoarm::ui {

/// The valid points of every view of a session, moved into the base frame, with what each
/// point came from, and the flange and camera pose of every view. Invalid (NaN) pixels are
/// dropped.
struct SceneCloud {
  std::vector<Eigen::Vector3f> points_base;  ///< metres, base frame
  std::vector<std::uint16_t> view_index;     ///< index into the manifest's views, per point
  std::vector<std::uint32_t> labels;         ///< truth label per point; empty without truth
  std::vector<core::Pose> T_base_tof;        ///< camera pose of each view
  std::vector<core::Pose> T_base_flange;     ///< arm flange pose of each view (manifest)
  core::Workspace workspace;                 ///< the manifest's working volume (base frame)
  std::string note;  ///< why truth labels are missing or ignored; empty when all is well

  bool hasTruthLabels() const { return !labels.empty(); }
};

/// Builds the scene cloud of a loaded session: p_base = T_base_flange * T_flange_tof * p_tof.
/// Truth labels are read from `<session>/truth/<view stem>_labels.pcd` when every view has
/// one of matching size; otherwise `labels` stays empty and `note` says why. Never fails:
/// the session itself was validated by core::loadSession.
SceneCloud buildSceneCloud(const core::LoadedSession& session);

}  // namespace phenoarm::ui
