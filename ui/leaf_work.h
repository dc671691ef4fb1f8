// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

#include <QMetaType>
#include <QString>

#include "core/types.h"

/// The leaf actions of the station (the thesis's Acquire, Take color image and Gripping) as
/// the GUI asks for them and the station worker reports them.
namespace phenoarm::ui {

enum class LeafAction {
  Locate,  ///< the thesis's Acquire: the leaf's target frame and the DSLR pose, planned only
  Image,   ///< Take color image: DSLR to the leaf, capture, record in the session
  Probe,   ///< Gripping: the gripper's TCP to the leaf centre and back
};

/// A leaf of a processed session and how to work on it.
struct LeafRequest {
  QString session_dir;
  int leaf_index = 0;
  /// The mountings in force (the calibration file's); empty: the session's.
  std::optional<core::Pose> T_flange_dslr;
  std::optional<core::Pose> T_flange_gripper;
  int settle_ms = 200;  ///< wait at the leaf before the shot
  /// Image: also when the leaf was imaged before (a new file; the earlier one stays).
  bool retake = true;
  /// The DSLR backend: "sim" (the session's simulated plant), "replay" (replay_folder's
  /// images) or "gphoto2".
  QString dslr_backend = QStringLiteral("sim");
  QString replay_folder;
};

/// What a leaf action did.
struct LeafOutcome {
  LeafAction action = LeafAction::Locate;
  QString session_dir;
  int leaf_index = 0;
  QString error;    ///< empty on success; says why not and what to do
  QString summary;  ///< one line for the panel and the log
  QString image_file;  ///< Image: the recorded file, absolute
  bool reachable = false;  ///< Locate: a DSLR pose passed every check
  /// Locate: the planned DSLR pose; Image: the DSLR pose the arm reached; Probe: the gripper
  /// frame the arm reached.
  std::optional<core::Pose> T_base_tool;
  /// The leaf's target frame (origin at the centre, z along the surface normal), when found.
  std::optional<core::Pose> T_base_leaf;
};

}  // namespace phenoarm::ui

Q_DECLARE_METATYPE(phenoarm::ui::LeafOutcome)
