// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/image8.h"
#include "devices/dslr/sim_leaf_renderer.h"

namespace phenoarm::devices {

/// Linear RGB, 0..1 (before lighting and sRGB encoding).
using LinearRgb = std::array<double, 3>;

/// Everything a simulated leaf shot draws from its seed (SimLeafAppearance::seed), in one
/// place so that the flat renderer (renderSimLeaf) and the 3D one (SimPlantDslr) show the same
/// leaf texture for the same appearance.
struct SimLeafDraws {
  // Texture, in the leaf's own surface coordinates (millimetres).
  std::uint64_t noise_seed = 0;
  double vein_spacing_mm = 1.6;  ///< 1.2..2, between the parallel lateral veins
  double vein_contrast = 0.07;
  double midrib_width_mm = 2;
  LinearRgb base{};         ///< healthy green, varied per leaf
  LinearRgb chlorotic{};    ///< the yellow-green the streaks fade towards
  double streak_share = 0;  ///< of the blade, from the severity
  double paleness = 0;      ///< 0..1 of the way to `chlorotic`, from the severity
  double streak_length_mm = 10, streak_width_mm = 1.2;
  // Lighting of the shot.
  double gain = 1, gradient = 0, gradient_dir_rad = 0, cast = 0;
  // Placement of the flat renderer's leaf only (renderSimLeaf; the 3D one has the mesh).
  double angle_rad = 0, offset_u_mm = 0, offset_v_mm = 0, width_mm = 45, taper = 0;
  double bend_mm = 6;
};

/// Draws the shot's values from leaf.seed (deterministic; the draw order is fixed, so
/// renderSimLeaf's images do not change with this refactoring).
SimLeafDraws drawSimLeaf(const SimLeafAppearance& leaf);

/// Colour of the leaf surface at arc length `u_mm` along the blade and signed arc distance
/// `v_mm` across it from the midrib (0 = on the midrib): base green with blotches and fine
/// streaks of natural variation, veins parallel to the midrib every vein_spacing_mm, the pale
/// midrib, and, on an infected leaf, mosaic streaks elongated along u where u < symptoms_until_mm
/// (a 5 mm soft edge). The pattern is stationary: any origin of u gives the same statistics.
LinearRgb leafSurfaceColour(const SimLeafDraws& d, bool infected, double u_mm, double v_mm,
                            double symptoms_until_mm);

/// The dark, slightly textured background cloth at (x_mm, y_mm) in a plane facing the camera.
LinearRgb clothColour(const SimLeafDraws& d, double x_mm, double y_mm);

/// The shot's lighting variation at (x_mm, y_mm) from the image centre in a frame
/// `frame_width_mm` wide: the gain times a linear gradient along gradient_dir_rad. The colour
/// cast is applied by applyLighting.
double lightingGain(const SimLeafDraws& d, double x_mm, double y_mm, double frame_width_mm);

/// `rgb` times `light`, with the shot's colour cast (red up, blue down by `cast`).
LinearRgb applyLighting(const SimLeafDraws& d, const LinearRgb& rgb, double light);

/// The flat renderer's wavy leaf margin: half-width offset at `u_mm` along the blade, mm.
double leafMarginWobbleMm(const SimLeafDraws& d, double u_mm);

/// Gaussian blur of one float channel in place (separable, clamped border); no-op for
/// sigma < 0.2 px.
void blurChannel(std::vector<float>& img, int width, int height, double sigma);

/// sRGB-like encoding (gamma 1/2.2) of linear RGB plus sensor noise of `noise_sigma` grey
/// values, from a per-pixel hash of `noise_seed`: `linear` is width x height x 3.
core::Image8 encodeSensorImage(const std::vector<float>& linear, int width, int height,
                               double noise_sigma, std::uint64_t noise_seed);

/// Noise seed of a shot (encodeSensorImage), from the appearance's seed.
std::uint64_t sensorNoiseSeed(const SimLeafAppearance& leaf);

}  // namespace phenoarm::devices
