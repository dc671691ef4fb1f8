// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/view_merge.h"

namespace phenoarm::core {

MergedCloud mergeViews(const LoadedSession& session, const ViewMergeParams& params) {
  MergedCloud merged;
  std::size_t total = 0;
  for (const Cloud& view : session.views) total += view.size();
  merged.points_base.reserve(total);
  merged.view_index.reserve(total);
  merged.pixel_index.reserve(total);
  merged.confidence.reserve(total);
  merged.amplitude.reserve(total);

  for (std::size_t v = 0; v < session.views.size(); ++v) {
    const Cloud& view = session.views[v];
    const Eigen::Affine3f T_base_tof =
        (session.manifest.views[v].T_base_flange * session.manifest.calibration.T_flange_tof).cast<float>();
    merged.raw_samples += view.size();
    for (std::size_t i = 0; i < view.points.size(); ++i) {
      const TofPoint& p = view.points[i];
      if (!p.valid()) {
        ++merged.invalid_samples;
        continue;
      }
      if (view.has_amplitude && (p.confidence < params.min_confidence || p.amplitude < params.min_amplitude)) {
        ++merged.rejected_samples;
        continue;
      }
      merged.points_base.push_back(T_base_tof * Eigen::Vector3f(p.x, p.y, p.z));
      merged.view_index.push_back(static_cast<std::uint8_t>(v));
      merged.pixel_index.push_back(static_cast<std::uint32_t>(i));
      merged.confidence.push_back(p.confidence);
      merged.amplitude.push_back(p.amplitude);
    }
  }
  return merged;
}

}  // namespace phenoarm::core
