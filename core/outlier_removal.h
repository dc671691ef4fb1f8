// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"
#include "core/view_merge.h"

namespace phenoarm::core {

/// Which samples of an organised depth view are mixed ("flying") pixels. The defaults were
/// chosen on simulated V2-V5 plants (SR4000 model, 3 views at 0.8 m): of the plant-labelled
/// pixels landing more than 15 mm from the plant (mixed with what is behind) 97 % go, of
/// those on the plant's surface 5-6 % (mostly true leaf-edge pixels, low in confidence too).
struct FlyingPixelParams {
  /// Pixels below this confidence (0..1) go: a ToF pixel straddling a leaf edge and the
  /// background reads a range between the two and a low confidence. 0 disables the test.
  float min_confidence = 0.05f;
  /// A neighbour supports a pixel when the two points are closer than this times the
  /// pixel's range (metres per metre): neighbour spacing and range noise both grow with
  /// range. 0.02 is about 5 pixel pitches of an SR4000 (0.25 deg per pixel) and 4 sigma of
  /// the difference of two neighbours' range noise at 0.8 m.
  double max_jump_per_m = 0.02;
  /// Pixels with fewer supporting neighbours (of the 8 around) go; 1 keeps one-pixel-wide
  /// leaf tips, whose neighbours along the leaf support them. 0 disables the test.
  int min_support = 1;
};

/// An organised view with its flying pixels set invalid (NaN), and what was removed.
struct FlyingPixelResult {
  Cloud cloud;  ///< same size and layout as the input; removed pixels hold NaN, amplitude 0
  std::vector<std::uint8_t> keep;  ///< per pixel: 1 valid and kept, 0 invalid or removed
  std::size_t valid_in = 0;
  std::size_t low_confidence = 0;
  std::size_t unsupported = 0;  ///< passed the confidence test but lacked neighbours
  std::vector<std::string> warnings;
};

/// Removes mixed pixels from one view before merging: low confidence, or too few 8-connected
/// neighbours within max_jump_per_m * range in 3D (a mixed pixel lies on the ray between a
/// leaf and what is behind it, far from both; a run of mixed pixels along an edge could
/// support itself if their ranges agreed, but the mix, and so the range, changes from pixel
/// to pixel along a real edge, and support counts confident neighbours only). Needs no PCL.
/// An unorganised cloud (height 1) gets the confidence test only, with a warning; a cloud
/// without confidence fields gets the neighbour test only. Never fails; an empty cloud gives an empty result.
FlyingPixelResult removeFlyingPixels(const Cloud& view, const FlyingPixelParams& params = {});

/// Statistical outlier removal: mean distance to the k nearest neighbours against the
/// cloud-wide mean + std_multiplier * standard deviation of it (Rusu et al. 2008, as PCL's
/// StatisticalOutlierRemoval; the thesis used k = 10).
struct StatisticalOutlierParams {
  int k = 10;                   ///< neighbours, not counting the point itself
  double std_multiplier = 1.0;  ///< beta
};

/// Radius outlier removal: fewer than min_neighbours other points within radius_m.
struct RadiusOutlierParams {
  double radius_m = 0.01;
  int min_neighbours = 3;
};

/// The cloud without its outliers, with the decision per input point.
struct OutlierResult {
  MergedCloud cloud;
  std::vector<std::uint8_t> keep;  ///< per input point
  std::size_t removed = 0;
  /// Statistical: cloud-wide mean of the k-NN mean distances and the cut-off (metres);
  /// radius: the radius used for both.
  double mean_distance_m = 0.0;
  double threshold_m = 0.0;
  std::vector<std::string> warnings;
};

/// Statistical outlier removal (see StatisticalOutlierParams). Non-finite points are removed.
/// A cloud of k points or fewer is kept as it is, with a warning; k < 1 is treated as 1.
/// Re-entrant (the search grid lives in the call); exact k-nearest neighbours.
OutlierResult removeStatisticalOutliers(const MergedCloud& cloud,
                                        const StatisticalOutlierParams& params = {});

/// Radius outlier removal (see RadiusOutlierParams). Non-finite points are removed; a
/// radius <= 0 keeps everything with a warning. Re-entrant.
OutlierResult removeRadiusOutliers(const MergedCloud& cloud,
                                   const RadiusOutlierParams& params = {});

}  // namespace phenoarm::core
