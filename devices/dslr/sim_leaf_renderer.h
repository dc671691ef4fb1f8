// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

#include "core/image8.h"
#include "devices/dslr/dslr.h"

namespace phenoarm::devices {

/// Camera of the simulated DSLR: a Canon EOS 6D (36 x 24 mm, 5472 x 3648 px) with a 50 mm
/// lens, delivered scaled down by `scale` (1/8 gives 684 x 456 px, 0.21 mm per pixel on a
/// leaf 200 mm away, enough to resolve the 1.2-2 mm vein spacing and fast to render).
struct SimDslrCamera {
  double focal_length_mm = 50.0;
  double sensor_width_mm = 36.0;
  int full_width_px = 5472;
  int full_height_px = 3648;
  double scale = 1.0 / 8.0;
  double stand_off_m = 0.200;  ///< lens to leaf along the optical axis (the thesis's 200 mm)
  /// Aperture, for SimPlantDslr's thin-lens defocus (f/8 at 200 mm: about 1.7 px of blur
  /// 40 mm off the plane of focus); renderSimLeaf blurs by SimLeafAppearance instead.
  double f_number = 8.0;

  /// Intrinsics of the delivered image.
  DslrIntrinsics intrinsics() const;
};

/// One leaf as the simulated camera sees it. Everything random is drawn from `seed`;
/// the named parameters are the ones an experiment sets.
struct SimLeafAppearance {
  std::uint64_t seed = 1;
  bool infected = false;
  /// 0..1: the share of the blade with chlorotic streaks grows from about 6 % to 45 % and
  /// their paleness from 25 % to 90 % of the way to yellow-green. Mild cases (< 0.2) are hard.
  double severity = 0.5;
  /// 0..1: symptoms cover this share of the visible leaf length, counted from the base
  /// end (the thesis saw symptoms start near the base); 1 = the whole view.
  double extent = 1.0;
  /// Lighting variation drawn from the seed: gain up to +-this, a gradient across the frame of
  /// up to this, a colour cast of up to half of it.
  double lighting_variation = 0.25;
  /// Largest Gaussian blur (pixels, sigma) away from the focal plane; the leaf bends out of
  /// the plane at 200 mm over its length, so blur grows towards the image ends.
  double max_defocus_px = 1.5;
  double noise_sigma = 2.0;  ///< sensor noise, grey values of 255
};

/// Renders the leaf blade around its centre as a fronto-parallel 2D scene: the camera looks
/// along the leaf normal at the stand-off, the midrib runs roughly along image x (within
/// +-15 deg, the base towards -x), the leaf is 30-60 mm wide and centred within +-3 mm of the
/// optical axis. Leaf: green base colour varied per leaf, parallel lateral veins 1.2-2 mm
/// apart, a pale midrib, smooth blotches of natural variation; infected leaves get mosaic
/// streaks (elongated along the veins) of the given severity and extent. Then lighting,
/// defocus blur, sensor noise and sRGB encoding. Background: a dark, slightly textured cloth.
/// Not a 3D render of devices/sim's leaf meshes (SimPlantDslr is): curvature enters only
/// through the blur. The leaf texture is sim_leaf_texture.h's, with u from the leaf centre.
core::Image8 renderSimLeaf(const SimDslrCamera& camera, const SimLeafAppearance& leaf);

}  // namespace phenoarm::devices
