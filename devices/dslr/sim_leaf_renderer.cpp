// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_leaf_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "devices/sim/seeded_random.h"

namespace phenoarm::devices {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double lattice(std::uint64_t seed, long i, long j) {
  const std::uint64_t h = mix(seed ^ (static_cast<std::uint64_t>(i) * 0x100000001B3ull) ^
                              (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

/// Smooth value noise in [0, 1] with unit cell size.
double valueNoise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const long i = static_cast<long>(fx), j = static_cast<long>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const double a = lattice(seed, i, j), b = lattice(seed, i + 1, j);
  const double c = lattice(seed, i, j + 1), d = lattice(seed, i + 1, j + 1);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty;
}

/// Two octaves, about 0..1 with a mean of 0.5.
double fbm(std::uint64_t seed, double x, double y) {
  return (valueNoise(seed, x, y) * 2 + valueNoise(seed + 7, 2.03 * x, 2.03 * y)) / 3.0;
}

void blurChannel(std::vector<float>& img, int w, int h, double sigma) {
  if (sigma < 0.2) return;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<float> k(2 * r + 1);
  float sum = 0;
  for (int i = -r; i <= r; ++i)
    sum += k[i + r] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (auto& v : k) v /= sum;
  std::vector<float> tmp(img.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * img[y * w + std::clamp(x + i, 0, w - 1)];
      tmp[y * w + x] = acc;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * tmp[std::clamp(y + i, 0, h - 1) * w + x];
      img[y * w + x] = acc;
    }
  }
}

}  // namespace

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
  sim::SeededRandom rng(leaf.seed);
  const std::uint64_t nseed = mix(leaf.seed * 31 + 5);

  // Leaf geometry in millimetres on the leaf plane.
  const double mm_per_px = camera.stand_off_m * 1000.0 / K.fx;
  const double angle = rng.uniform(-15, 15) * kPi / 180;
  const double off_u = rng.uniform(-3, 3), off_v = rng.uniform(-3, 3);
  const double width = rng.uniform(30, 60);
  const double taper = rng.uniform(0.0, 0.15);  // narrower towards the tip (+u), per 100 mm
  const double vein_spacing = rng.uniform(1.2, 2.0);
  const double vein_contrast = rng.uniform(0.04, 0.10);
  const double midrib_width = rng.uniform(1.5, 3.0);
  const double bend_mm = rng.uniform(3, 12);  // out-of-plane sag at the image ends
  // Base colour (linear RGB), varied per leaf: darker or lighter, more or less yellow.
  const double shade = rng.uniform(0.8, 1.15), yellow = rng.uniform(-0.04, 0.04);
  const double base[3] = {(0.10 + yellow) * shade, 0.30 * shade, 0.05 * shade};
  const double chlorotic[3] = {0.42, 0.50, 0.10};
  const double sev = std::clamp(leaf.severity, 0.0, 1.0);
  const double streak_share = 0.06 + 0.39 * sev;
  const double paleness = 0.25 + 0.65 * sev;
  const double streak_len = rng.uniform(6, 14), streak_wid = rng.uniform(0.8, 1.6);
  const double half_u = (W / 2.0) * mm_per_px / std::cos(angle);  // visible half-length
  const double extent_end = -half_u + 2 * half_u * std::clamp(leaf.extent, 0.0, 1.0);

  // Lighting.
  const double lv = leaf.lighting_variation;
  const double gain = 1.0 + rng.uniform(-lv, lv);
  const double grad = rng.uniform(-lv, lv), grad_dir = rng.uniform(0, 2 * kPi);
  const double cast = rng.uniform(-lv / 2, lv / 2);

  std::vector<float> sharp(static_cast<std::size_t>(W) * H * 3),
      defocus(static_cast<std::size_t>(W) * H);
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const double X = (x - K.cx) * mm_per_px, Y = (y - K.cy) * mm_per_px;
      const double u = X * ca + Y * sa - off_u, v = -X * sa + Y * ca - off_v;
      const double half_w = width / 2 * (1 - taper * u / 100) +
                            0.3 * std::sin(u * 0.9 + fbm(nseed + 3, u / 20, 0) * 6);
      double rgb[3];
      if (std::abs(v) < half_w) {
        // Natural variation: broad blotches and fine streaks along the veins.
        const double blotch = 0.85 + 0.3 * fbm(nseed + 11, u / 15, v / 15);
        const double fine = 0.96 + 0.08 * fbm(nseed + 13, u / 4, v / 0.6);
        const double phase = std::abs(v) / vein_spacing;
        const double dv = (phase - std::floor(phase) - 0.5) * vein_spacing;  // to the nearest vein
        const double vein = 1 + vein_contrast * std::exp(-dv * dv / (2 * 0.15 * 0.15));
        const double mid = std::exp(-v * v / (2 * (midrib_width / 2) * (midrib_width / 2)));
        double chl = 0;
        if (leaf.infected) {
          const double s = fbm(nseed + 17, u / streak_len, v / streak_wid);
          // fbm is near-normal about 0.5 with sd ~0.16: threshold for the wanted share.
          const double z = 0.5 + 0.16 * (1.0 - 2.0 * streak_share) * 2.2;
          const double edge = std::clamp((s - z) / 0.04, 0.0, 1.0);
          const double along = std::clamp((extent_end - u) / 5.0 + 0.5, 0.0, 1.0);
          chl = paleness * edge * along;
        }
        for (int c = 0; c < 3; ++c) {
          double col = base[c] + (chlorotic[c] - base[c]) * chl;
          col = col * blotch * fine * vein;
          col += mid * 0.35 * (0.55 - col);  // the midrib is paler
          rgb[c] = col;
        }
        defocus[y * W + x] = static_cast<float>(std::min(1.0, std::pow(std::abs(u) / half_u, 2)));
      } else {
        const double cloth = 0.035 * (0.8 + 0.4 * fbm(nseed + 23, X / 3, Y / 3));
        rgb[0] = cloth * 1.05;
        rgb[1] = cloth;
        rgb[2] = cloth * 0.95;
        defocus[y * W + x] = 1.0f;
      }
      const double light =
          gain * (1 + grad * ((X * std::cos(grad_dir) + Y * std::sin(grad_dir)) / (W * mm_per_px)));
      sharp[(static_cast<std::size_t>(y) * W + x) * 3 + 0] =
          static_cast<float>(rgb[0] * light * (1 + cast));
      sharp[(static_cast<std::size_t>(y) * W + x) * 3 + 1] = static_cast<float>(rgb[1] * light);
      sharp[(static_cast<std::size_t>(y) * W + x) * 3 + 2] =
          static_cast<float>(rgb[2] * light * (1 - cast));
    }
  }
  // Defocus: the leaf sags bend_mm out of the focal plane at the ends; blend a lightly and a
  // strongly blurred copy by the squared distance along the leaf.
  const double sigma_focus = 0.5,
               sigma_far = std::max(sigma_focus, leaf.max_defocus_px * bend_mm / 12.0);
  std::vector<float> near_c(static_cast<std::size_t>(W) * H), far_c;
  core::Image8 out = core::Image8::zeros(W, H, 3);
  // sRGB-like encoding through a table; sensor noise from the per-pixel hash (sum of three
  // uniforms, sd 1), both much cheaper than pow() and Box-Muller per sample.
  std::vector<double> encode(4097);
  for (int i = 0; i <= 4096; ++i) encode[i] = std::pow(i / 4096.0, 1 / 2.2) * 255.0;
  const std::uint64_t noise_seed = mix(leaf.seed + 99);
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < near_c.size(); ++i) near_c[i] = sharp[i * 3 + c];
    far_c = near_c;
    blurChannel(near_c, W, H, sigma_focus);
    blurChannel(far_c, W, H, sigma_far);
    for (std::size_t i = 0; i < near_c.size(); ++i) {
      const double lin = near_c[i] + (far_c[i] - near_c[i]) * defocus[i];
      const double srgb = encode[static_cast<std::size_t>(std::clamp(lin, 0.0, 1.0) * 4096.0)];
      const long k = static_cast<long>(i * 3 + c);
      const double n = (lattice(noise_seed, k, 0) + lattice(noise_seed, k, 1) +
                        lattice(noise_seed, k, 2) - 1.5) *
                       2.0;
      out.pixels[i * 3 + c] =
          static_cast<std::uint8_t>(std::clamp(std::lround(srgb + leaf.noise_sigma * n), 0L, 255L));
    }
  }
  return out;
}

}  // namespace phenoarm::devices
