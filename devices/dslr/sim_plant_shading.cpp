// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_shading.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/types.h"

namespace phenoarm::devices {
namespace {

constexpr double kInFocusSigmaPx = 0.5;

}  // namespace

double simDefocusSigmaPx(const SimDslrCamera& camera, double depth_m, double focus_m,
                         double max_px) {
  const double f = camera.focal_length_mm, zf = focus_m * 1e3;
  const double aperture = f / camera.f_number;
  const double pitch_mm = camera.sensor_width_mm / camera.full_width_px / camera.scale;
  double circle_mm = aperture * f / (zf - f);  // at infinity
  if (std::isfinite(depth_m)) {
    const double z = depth_m * 1e3;
    circle_mm *= std::abs(z - zf) / z;
  }
  const double defocus = circle_mm / pitch_mm / 4.0;
  return std::min(max_px, std::hypot(kInFocusSigmaPx, defocus));
}

core::Image8 shadeSimPlantFrame(const SimPlantFrame& frame, const SimDslrCamera& camera,
                                const std::vector<SimLeafLook>& leaves, const SimPlantShot& shot) {
  const DslrIntrinsics K = camera.intrinsics();
  const int W = frame.width, H = frame.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  const double mm_per_px = shot.focus_depth_m * 1e3 / K.fx;  // in the plane of focus
  const double frame_mm = W * mm_per_px;
  const Eigen::Vector3f light = shot.light_dslr.cast<float>();
  const double max_blur = std::max(kInFocusSigmaPx, shot.max_blur_px);

  // Two layers: the plant (premultiplied colour and coverage) and the cloth behind it, so
  // that a blurred background does not smear an in-focus leaf edge into it.
  std::vector<float> plant(n * 4, 0.0f), cloth(n * 3), sigma_weighted(n, 0.0f);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      const double X = (x - K.cx) * mm_per_px, Y = (y - K.cy) * mm_per_px;
      const double gain = lightingGain(shot.lighting, X, Y, frame_mm);
      const LinearRgb bg = applyLighting(shot.lighting, clothColour(shot.lighting, X, Y), gain);
      for (int c = 0; c < 3; ++c) cloth[i * 3 + c] = static_cast<float>(bg[c]);
      const float z = frame.depth[i];
      if (frame.label[i] == core::kLabelBackground || !std::isfinite(z)) continue;
      const Eigen::Vector3f p(static_cast<float>((x - K.cx) / K.fx) * z,
                              static_cast<float>((y - K.cy) / K.fy) * z, z);
      const float lambert = std::abs(frame.normal_dslr[i].dot((light - p).normalized()));
      const double shading = shot.ambient + (1.0 - shot.ambient) * lambert;
      const std::uint32_t label = frame.label[i];
      const int leaf =
          core::isLeafLabel(label) ? static_cast<int>(label - core::kLabelLeafBase) : 0;
      LinearRgb rgb = kSimStemColour;
      if (leaf >= 1 && leaf <= static_cast<int>(leaves.size())) {
        const SimLeafLook& look = leaves[leaf - 1];
        rgb = leafSurfaceColour(look.draws, look.infected, frame.surface_mm[i].x(),
                                frame.surface_mm[i].y(), look.symptoms_until_mm);
      }
      const LinearRgb lit = applyLighting(shot.lighting, rgb, gain * shading);
      for (int c = 0; c < 3; ++c) plant[i * 4 + c] = static_cast<float>(lit[c]);
      plant[i * 4 + 3] = 1.0f;
      sigma_weighted[i] =
          static_cast<float>(simDefocusSigmaPx(camera, z, shot.focus_depth_m, max_blur));
    }
  }

  // Each pixel's blur: its own surface's; off the plant, that of the plant nearby (a
  // coverage-weighted average over the largest blur), so that a blurred leaf spreads over
  // the cloth and a sharp one does not.
  std::vector<float> coverage(n), sigma(n);
  for (std::size_t i = 0; i < n; ++i) coverage[i] = plant[i * 4 + 3];
  std::vector<float> near_cov = coverage, near_sigma = sigma_weighted;
  blurChannel(near_cov, W, H, max_blur);
  blurChannel(near_sigma, W, H, max_blur);
  for (std::size_t i = 0; i < n; ++i)
    sigma[i] = coverage[i] > 0       ? sigma_weighted[i]
               : near_cov[i] > 1e-3f ? near_sigma[i] / near_cov[i]
                                     : static_cast<float>(max_blur);

  // Blurred copies of the plant layer at sigmas doubling from the in-focus one up to the
  // largest; each pixel blends the two that bracket its sigma (on a log scale).
  std::vector<double> levels{kInFocusSigmaPx};
  while (levels.back() < max_blur) levels.push_back(std::min(max_blur, levels.back() * 2));
  std::vector<float> blurred(n * 4), channel(n);
  std::vector<std::vector<float>> copies(levels.size());
  for (int c = 0; c < 4; ++c) {
    for (std::size_t l = 0; l < levels.size(); ++l) {
      for (std::size_t i = 0; i < n; ++i) channel[i] = plant[i * 4 + c];
      blurChannel(channel, W, H, levels[l]);
      copies[l] = channel;
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t l = 0;
      while (l + 1 < levels.size() && levels[l + 1] < sigma[i]) ++l;
      float v = copies[l][i];
      if (l + 1 < levels.size()) {
        const double t = std::clamp(
            std::log(sigma[i] / levels[l]) / std::log(levels[l + 1] / levels[l]), 0.0, 1.0);
        v = static_cast<float>(copies[l][i] + (copies[l + 1][i] - copies[l][i]) * t);
      }
      blurred[i * 4 + c] = v;
    }
  }
  // The cloth hangs far behind the plant: out of focus by the limit of the thin lens.
  const double cloth_sigma = simDefocusSigmaPx(camera, std::numeric_limits<double>::infinity(),
                                               shot.focus_depth_m, max_blur);
  std::vector<float> out(n * 3);
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < n; ++i) channel[i] = cloth[i * 3 + c];
    blurChannel(channel, W, H, cloth_sigma);
    for (std::size_t i = 0; i < n; ++i) {
      const float a = std::clamp(blurred[i * 4 + 3], 0.0f, 1.0f);
      out[i * 3 + c] = blurred[i * 4 + c] + (1.0f - a) * channel[i];  // plant over cloth
    }
  }
  return encodeSensorImage(out, W, H, shot.noise_sigma, shot.noise_seed);
}

}  // namespace phenoarm::devices
