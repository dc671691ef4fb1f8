// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/image8.h"
#include "devices/dslr/sim_leaf_renderer.h"
#include "devices/dslr/sim_leaf_texture.h"
#include "devices/dslr/sim_plant_raster.h"

namespace phenoarm::devices {

/// How one leaf of the simulated plant looks, whichever shot shows it.
struct SimLeafLook {
  SimLeafDraws draws;  ///< texture (drawSimLeaf of the leaf's appearance)
  bool infected = false;
  /// Symptoms from the leaf base up to this arc length (the appearance's extent times the
  /// leaf's length), mm.
  double symptoms_until_mm = 0;
};

/// Light, focus and sensor of one shot of the simulated plant.
struct SimPlantShot {
  SimLeafDraws lighting;  ///< its gain, gradient and colour cast are used (drawSimLeaf of the shot)
  double focus_depth_m = 0.2;
  /// The lamp, in the camera frame, metres: just above the lens.
  Eigen::Vector3d light_dslr{0.0, -0.05, 0.0};
  /// Share of the light that does not depend on the surface's orientation.
  double ambient = 0.35;
  double max_blur_px = 4.0;  ///< largest defocus blur (sigma) of anything far out of focus
  double noise_sigma = 2.0;
  std::uint64_t noise_seed = 0;
};

/// Plain green of the stem, linear RGB.
inline constexpr LinearRgb kSimStemColour{0.09, 0.24, 0.05};

/// Defocus blur (Gaussian sigma, delivered pixels) of a point at `depth_m` with the lens
/// focused at `focus_m`: the thin-lens blur circle, diameter A f |z - z_f| / (z (z_f - f))
/// with the aperture A = f / f_number, taken as a disc (sigma = diameter / 4), combined
/// with 0.5 px of lens and demosaicing softness and capped at `max_px`. +inf depth (nothing
/// hit): the limit, A f / (z_f - f).
double simDefocusSigmaPx(const SimDslrCamera& camera, double depth_m, double focus_m,
                         double max_px);

/// Turns a rasterized frame into the delivered image: each pixel's surface coloured (leaf k:
/// leafSurfaceColour of leaves[k - 1] at its surface coordinates; the stem and labels beyond
/// `leaves` kSimStemColour), lit by the lamp (Lambert, two-sided) plus ambient, times the
/// shot's lighting variation. Depth of field in two layers: the plant blurred by
/// simDefocusSigmaPx of each pixel's depth (blended between copies blurred at doubling
/// sigmas; off the plant, the blur of the plant nearby), composited over the cloth (in the
/// plane of focus for its texture, blurred as at infinity). Then sensor noise and sRGB.
core::Image8 shadeSimPlantFrame(const SimPlantFrame& frame, const SimDslrCamera& camera,
                                const std::vector<SimLeafLook>& leaves, const SimPlantShot& shot);

}  // namespace phenoarm::devices
