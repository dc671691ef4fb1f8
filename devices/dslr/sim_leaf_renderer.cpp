// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_leaf_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "devices/dslr/sim_leaf_texture.h"

namespace phenoarm::devices {

DslrIntrinsics SimDslrCamera::intrinsics() const {
  DslrIntrinsics k;
  k.width = static_cast<int>(std::lround(full_width_px * scale));
  k.height = static_cast<int>(std::lround(full_height_px * scale));
  const double pitch_mm = sensor_width_mm / full_width_px / scale;
  k.fx = k.fy = focal_length_mm / pitch_mm;
  k.cx = (k.width - 1) / 2.0;
  k.cy = (k.height - 1) / 2.0;
  return k;
}

core::Image8 renderSimLeaf(const SimDslrCamera& camera, const SimLeafAppearance& leaf) {
  const DslrIntrinsics K = camera.intrinsics();
  const int W = K.width, H = K.height;
  const SimLeafDraws d = drawSimLeaf(leaf);

  // Leaf geometry in millimetres on the leaf plane.
  const double mm_per_px = camera.stand_off_m * 1000.0 / K.fx;
  const double half_u = (W / 2.0) * mm_per_px / std::cos(d.angle_rad);  // visible half-length
  const double extent_end = -half_u + 2 * half_u * std::clamp(leaf.extent, 0.0, 1.0);

  std::vector<float> sharp(static_cast<std::size_t>(W) * H * 3),
      defocus(static_cast<std::size_t>(W) * H);
  const double ca = std::cos(d.angle_rad), sa = std::sin(d.angle_rad);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const double X = (x - K.cx) * mm_per_px, Y = (y - K.cy) * mm_per_px;
      const double u = X * ca + Y * sa - d.offset_u_mm, v = -X * sa + Y * ca - d.offset_v_mm;
      const double half_w = d.width_mm / 2 * (1 - d.taper * u / 100) + leafMarginWobbleMm(d, u);
      LinearRgb rgb;
      if (std::abs(v) < half_w) {
        rgb = leafSurfaceColour(d, leaf.infected, u, v, extent_end);
        defocus[y * W + x] = static_cast<float>(std::min(1.0, std::pow(std::abs(u) / half_u, 2)));
      } else {
        rgb = clothColour(d, X, Y);
        defocus[y * W + x] = 1.0f;
      }
      const LinearRgb lit = applyLighting(d, rgb, lightingGain(d, X, Y, W * mm_per_px));
      for (int c = 0; c < 3; ++c)
        sharp[(static_cast<std::size_t>(y) * W + x) * 3 + c] = static_cast<float>(lit[c]);
    }
  }
  // Defocus: the leaf sags bend_mm out of the focal plane at the ends; blend a lightly and a
  // strongly blurred copy by the squared distance along the leaf.
  const double sigma_focus = 0.5,
               sigma_far = std::max(sigma_focus, leaf.max_defocus_px * d.bend_mm / 12.0);
  std::vector<float> near_c(static_cast<std::size_t>(W) * H), far_c;
  std::vector<float> blended(sharp.size());
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < near_c.size(); ++i) near_c[i] = sharp[i * 3 + c];
    far_c = near_c;
    blurChannel(near_c, W, H, sigma_focus);
    blurChannel(far_c, W, H, sigma_far);
    for (std::size_t i = 0; i < near_c.size(); ++i)
      blended[i * 3 + c] = near_c[i] + (far_c[i] - near_c[i]) * defocus[i];
  }
  return encodeSensorImage(blended, W, H, leaf.noise_sigma, sensorNoiseSeed(leaf));
}

}  // namespace phenoarm::devices
