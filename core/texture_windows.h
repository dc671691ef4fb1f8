// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "core/image8.h"
#include "core/leaf_image_segmentation.h"
#include "core/result.h"

namespace phenoarm::core {

/// Where texture is sampled on the leaf.
enum class WindowLayout {
  /// The thesis's single square at the image centre, where the camera was aimed at the leaf
  /// centre.
  Centre,
  /// `count` squares spaced evenly along the leaf's long axis across the leaf's visible
  /// length, each re-centred across the leaf: the thesis's suggested fix for symptoms that
  /// start near the leaf base and miss the centre square.
  AlongLeaf,
};

/// Texture window settings; pixel sizes are of the image handed in.
struct TextureWindowParams {
  WindowLayout layout = WindowLayout::AlongLeaf;
  int side_px = 96;  ///< window side; about 20 mm on the leaf at the sim's default intrinsics
  int count = 5;     ///< AlongLeaf: windows tried
  /// A window is used only when at least this share of it is leaf; the GLCM then counts
  /// pairs inside the leaf mask only.
  double min_leaf_fraction = 0.85;
};

/// One square window, rotated so that its x axis runs along the leaf's long axis (the veins),
/// so that the GLCM's directions mean the same on every leaf.
struct TextureWindow {
  double centre_x = 0, centre_y = 0;  ///< in the image, pixels
  double angle_rad = 0;               ///< window x axis in the image
  /// Signed position of the centre along the leaf axis from the leaf centroid, pixels.
  double along_px = 0;
  double leaf_fraction = 0;
  Image8 grey;  ///< side x side luma (0.299 R + 0.587 G + 0.114 B), bilinear
  Image8 mask;  ///< side x side, 255 = leaf
};

/// Cuts the windows of `params.layout` out of `rgb`. Fails with InvalidInput for a
/// non-RGB image, a mask of another size or a side < 8 px, and with NotFound when no window
/// reaches min_leaf_fraction ("the leaf is too narrow for <side> px windows: use smaller
/// windows or move the camera closer").
Result<std::vector<TextureWindow>> extractTextureWindows(const Image8& rgb,
                                                         const LeafImageSegmentation& leaf,
                                                         const TextureWindowParams& params = {});

}  // namespace phenoarm::core
