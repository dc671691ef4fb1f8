// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/session.h"

namespace phenoarm::core {

/// Which samples of a view are trusted enough to enter the merged cloud.
struct ViewMergeParams {
  /// Minimum per-pixel confidence (0..1). Mixed pixels at leaf edges read low; 0 keeps all.
  float min_confidence = 0.0f;
  /// Minimum amplitude (sensor units); weak returns are noisy. 0 keeps all.
  float min_amplitude = 0.0f;
};

/// The views of a session in the base frame, one entry per kept sample. The per-point
/// arrays are parallel: all have points_base.size() entries (see cloud_selection.h).
struct MergedCloud {
  std::vector<Eigen::Vector3f> points_base;
  std::vector<std::uint8_t> view_index;  ///< which view each point came from
  /// Source pixel of each point in its view (row * width + col), e.g. to look up
  /// truth/view_NN_labels.pcd or the organised neighbours of a point.
  std::vector<std::uint32_t> pixel_index;
  std::vector<float> confidence;
  std::vector<float> amplitude;
  std::size_t raw_samples = 0;       ///< all pixels of all views
  std::size_t invalid_samples = 0;   ///< NaN (no return)
  std::size_t rejected_samples = 0;  ///< below the confidence or amplitude threshold
};

/// Transforms every view into the base frame, T_base_tof = T_base_flange * T_flange_tof,
/// keeping the samples that pass the thresholds. Views without amplitude fields pass the
/// amplitude and confidence tests.
MergedCloud mergeViews(const LoadedSession& session, const ViewMergeParams& params);

}  // namespace phenoarm::core
