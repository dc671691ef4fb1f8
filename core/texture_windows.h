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
  /// Window side. 48 px = 10 mm at the sim's default intrinsics (1/8 of a Canon EOS 6D +
  /// 50 mm at 200 mm, 0.21 mm/px), chosen on leaves rendered from simulated plants (bench-
  /// diagnosis, 3d, 48 + 48 plants, 2 top leaves, 3 days; per leaf image on the odd plants,
  /// images without a window that is 85 % leaf): 96 px, the former default fitted to the flat
  /// renderer's 30-60 mm wide blades: 74.5 %, 126 of 576 undiagnosable (the plants' leaves are
  /// 7-40 mm wide, and narrower where folded or seen obliquely); 64 px: 77.9 %, 43; 48 px:
  /// 76.4 %, 9; 32 px: 71.2 %, 2 (too few pixel pairs per window). 48 px keeps nearly every
  /// image at an accuracy within the spread of 64 px (with 24 + 24 plants 48 px led: 84.0 %
  /// against 78.5 %, none undiagnosable); nine windows instead of five changed little.
  /// A side from each leaf's measured width would change the texture's scale between leaves,
  /// which one model would then have to absorb.
  int side_px = 48;
  int count = 5;  ///< AlongLeaf: windows tried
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
  /// side x side values of the colour channel handed to extractTextureWindows (bilinear,
  /// row-major); empty without one.
  std::vector<float> channel;
};

/// Cuts the windows of `params.layout` out of `rgb` and, when given, out of `channel` (one
/// value per pixel of `rgb`, row-major, e.g. computeColourChannel's) with the same sampling.
/// Fails with InvalidInput for a non-RGB image, a mask or channel of another size or a side
/// < 8 px, and with NotFound when no window
/// reaches min_leaf_fraction ("the leaf is too narrow for <side> px windows: use smaller
/// windows or move the camera closer").
Result<std::vector<TextureWindow>> extractTextureWindows(
    const Image8& rgb, const LeafImageSegmentation& leaf, const TextureWindowParams& params = {},
    const std::vector<float>* channel = nullptr);

}  // namespace phenoarm::core
