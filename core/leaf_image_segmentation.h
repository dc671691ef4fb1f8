// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/image8.h"
#include "core/result.h"

namespace phenoarm::core {

/// How leaf pixels are told from the background.
enum class LeafSegmentationMethod {
  /// Otsu's threshold on the excess-green index ExG = 2g - r - b of the chromatic
  /// coordinates r = R / (R + G + B) etc. (Woebbecke et al. 1995; Meyer and Neto 2008),
  /// clamped to [min_exg, max_exg] so that a leaf filling the frame is not split in two.
  ExcessGreenOtsu,
  /// Fixed HSV box (the thesis's approach), OpenCV units: H 0..180, S and V 0..255.
  HsvThreshold,
};

/// Segmentation settings. The defaults separate green to yellow-green leaf tissue (ExG about
/// 0.2..0.6, chlorotic streaks and the midrib down to about 0.12) from a grey or dark
/// background (ExG near 0).
struct LeafSegmentationParams {
  LeafSegmentationMethod method = LeafSegmentationMethod::ExcessGreenOtsu;
  double min_exg = 0.06;  ///< the Otsu threshold is raised to at least this
  /// and lowered to at most this: keeps yellowed tissue and the pale midrib (ExG about 0.15
  /// in the sim), which would otherwise cut the leaf in two along its length.
  double max_exg = 0.10;
  int min_brightness =
      30;  ///< R + G + B below this (of 765) is background: chromaticity is noise there
  int hsv_low[3] = {20, 40, 40};     ///< HsvThreshold: lower H, S, V
  int hsv_high[3] = {90, 255, 255};  ///< HsvThreshold: upper H, S, V
  int open_px = 3;                   ///< opening kernel (odd, 0 = none): removes speckle
  int close_px = 7;                  ///< closing kernel (odd, 0 = none): bridges veins and streaks
  bool fill_holes = true;
  double min_area_fraction = 0.02;  ///< smaller leaves count as "no leaf in view"
  /// Keep the leaf component that contains the image centre, or else lies nearest to it,
  /// among those of at least min_area_fraction; false: the largest component. The camera is
  /// aimed at the leaf centre along its normal, so the centre pixel shows the target leaf; the
  /// largest green region is often an out-of-focus leaf nearer the lens or beside it.
  bool prefer_centre = true;
  /// Cut the leaf mask along sharp grey-level edges (Canny on the grey image smoothed by
  /// 1.5 px, hysteresis edge_low / edge_high on the Sobel magnitude, edges widened to
  /// edge_width_px) before choosing the component, then grow the chosen part back by the cut's
  /// width inside the mask. Separates the in-focus target leaf from the leaves that overlap
  /// it in the image (a blurred leaf behind or beside it is one green region with it), which
  /// would otherwise tilt the leaf axis and put windows and whole-leaf features on them. A
  /// chosen part below min_area_fraction keeps the uncut component. Off: the thesis's mask.
  bool split_at_edges = false;
  double edge_low = 25, edge_high = 60;
  int edge_width_px = 5;
};

/// The leaf in one colour image: its mask and principal axis.
struct LeafImageSegmentation {
  Image8 mask;           ///< 1 channel, 255 = leaf (the chosen component, holes filled)
  double threshold = 0;  ///< ExG threshold used (ExcessGreenOtsu), else 0
  long area_px = 0;
  double centroid_x = 0, centroid_y = 0;  ///< pixels
  /// Direction of the leaf's long axis (largest second moment), radians from image +x
  /// towards +y, in (-pi/2, pi/2]. Which end is the leaf base is not known from the mask.
  double axis_angle_rad = 0;
  double elongation = 1;  ///< sqrt of the ratio of the two second moments (1 = round)
};

/// Segments the leaf in an RGB image (3 channels). Fails with InvalidInput for a non-RGB
/// image and NotFound when no leaf component reaches min_area_fraction of the image ("no leaf
/// in view: aim the camera at a leaf or check the lighting"). Which component is kept:
/// params.prefer_centre.
Result<LeafImageSegmentation> segmentLeafImage(const Image8& rgb,
                                               const LeafSegmentationParams& params = {});

}  // namespace phenoarm::core
