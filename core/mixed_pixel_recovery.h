// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/session.h"
#include "core/view_merge.h"

namespace phenoarm::core {

/// How one view saw the scene: where its camera was and the layout of its image, so that
/// MergedCloud::pixel_index can be turned back into image neighbours.
struct ViewGeometry {
  Eigen::Vector3d origin_base = Eigen::Vector3d::Zero();  ///< camera centre, base frame
  std::uint32_t width = 0;                               ///< image columns (0: unorganised)
  std::uint32_t height = 0;                              ///< image rows
};

/// The geometry of every view of a loaded session (T_base_flange * T_flange_tof centre and
/// the recorded cloud's size), in the order MergedCloud::view_index counts them.
std::vector<ViewGeometry> viewGeometry(const LoadedSession& session);

/// Parameters of recoverMixedPixels.
struct MixedPixelParams {
  /// Samples below this confidence are mixed or weak (the segmentation's trust threshold).
  float min_confidence = 0.5f;
  /// Rings of pixels grown outwards from trusted ones: how far a thin tip is followed, in
  /// pixels (about 3.5 mm each at 0.8 m).
  int max_rings = 8;
  /// Window half size (pixels) of the local range plane fitted around a pixel.
  int window = 2;
  /// Range change per pixel of image distance still taken as the same surface (metres): a
  /// leaf seen at 70 deg from face-on changes range about this fast.
  double same_surface_slope_m = 0.009;
  /// A mixed pixel reads farther than its foreground, never much nearer: a prediction more
  /// than this beyond the measured range belongs to another surface.
  double range_tolerance_m = 0.01;
  /// A trusted neighbour this far behind the prediction is background; a weak pixel reading
  /// within this of it saw only that background and is not recovered.
  double background_gap_m = 0.02;
  /// Confidence given to recovered samples: at the trust threshold, so segmentation uses
  /// them as surface samples.
  float recovered_confidence = 0.5f;
};

/// What recoverMixedPixels did.
struct MixedPixelResult {
  MergedCloud cloud;  ///< the input, with recovered samples moved and re-rated
  std::vector<std::uint8_t> recovered;  ///< per point: 1 where the sample was recovered
  std::size_t weak = 0;                 ///< samples below min_confidence in the input
  std::size_t recovered_count = 0;
};

/// Edge-aware recovery of mixed pixels at leaf margins and thin tips. A pixel straddling a
/// leaf edge and the background reads a range in between, so its point flies off behind the
/// leaf while its viewing ray still passes through the leaf. Working in each view's image,
/// rings of weak pixels around trusted ones are given the range that a plane fitted to
/// their nearest-surface neighbours predicts, and moved along their own rays to it; rings
/// grow outwards, so a tip that no pixel covers fully is followed pixel by pixel.
///
/// Needs view_index, pixel_index and confidence (else the cloud is returned unchanged) and
/// the views' image sizes; views without a size are left alone. Points are never added or
/// removed, so per-point arrays stay parallel. The cloud is taken by value: move it in to
/// avoid a copy. Run it on the merged views before the crop and the outlier filters (and
/// instead of a flying-pixel filter): a tip's mixed pixels read between the tip and the wall
/// behind, often outside the crop box, and the filters would delete them first.
MixedPixelResult recoverMixedPixels(MergedCloud cloud, const std::vector<ViewGeometry>& views,
                                    const MixedPixelParams& params = {});

}  // namespace phenoarm::core
