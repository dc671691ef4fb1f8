// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_leaf_texture.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

SimLeafDraws drawSimLeaf(const SimLeafAppearance& leaf) {
  // The order of the draws is renderSimLeaf's original one: changing it changes every image.
  sim::SeededRandom rng(leaf.seed);
  SimLeafDraws d;
  d.noise_seed = mix(leaf.seed * 31 + 5);
  d.angle_rad = rng.uniform(-15, 15) * kPi / 180;
  d.offset_u_mm = rng.uniform(-3, 3);
  d.offset_v_mm = rng.uniform(-3, 3);
  d.width_mm = rng.uniform(30, 60);
  d.taper = rng.uniform(0.0, 0.15);  // narrower towards the tip (+u), per 100 mm
  d.vein_spacing_mm = rng.uniform(1.2, 2.0);
  d.vein_contrast = rng.uniform(0.04, 0.10);
  d.midrib_width_mm = rng.uniform(1.5, 3.0);
  d.bend_mm = rng.uniform(3, 12);  // out-of-plane sag at the image ends
  // Base colour (linear RGB), varied per leaf: darker or lighter, more or less yellow.
  const double shade = rng.uniform(0.8, 1.15), yellow = rng.uniform(-0.04, 0.04);
  d.base = {(0.10 + yellow) * shade, 0.30 * shade, 0.05 * shade};
  d.chlorotic = {0.42, 0.50, 0.10};
  const double sev = std::clamp(leaf.severity, 0.0, 1.0);
  d.streak_share = 0.06 + 0.39 * sev;
  d.paleness = 0.25 + 0.65 * sev;
  d.streak_length_mm = rng.uniform(6, 14);
  d.streak_width_mm = rng.uniform(0.8, 1.6);
  const double lv = leaf.lighting_variation;
  d.gain = 1.0 + rng.uniform(-lv, lv);
  d.gradient = rng.uniform(-lv, lv);
  d.gradient_dir_rad = rng.uniform(0, 2 * kPi);
  d.cast = rng.uniform(-lv / 2, lv / 2);
  return d;
}

LinearRgb leafSurfaceColour(const SimLeafDraws& d, bool infected, double u, double v,
                            double symptoms_until_mm) {
  // Natural variation: broad blotches and fine streaks along the veins.
  const double blotch = 0.85 + 0.3 * fbm(d.noise_seed + 11, u / 15, v / 15);
  const double fine = 0.96 + 0.08 * fbm(d.noise_seed + 13, u / 4, v / 0.6);
  const double phase = std::abs(v) / d.vein_spacing_mm;
  const double dv = (phase - std::floor(phase) - 0.5) * d.vein_spacing_mm;  // to the nearest vein
  const double vein = 1 + d.vein_contrast * std::exp(-dv * dv / (2 * 0.15 * 0.15));
  const double half_mid = d.midrib_width_mm / 2;
  const double mid = std::exp(-v * v / (2 * half_mid * half_mid));
  double chl = 0;
  if (infected) {
    const double s = fbm(d.noise_seed + 17, u / d.streak_length_mm, v / d.streak_width_mm);
    // fbm is near-normal about 0.5 with sd ~0.16: threshold for the wanted share.
    const double z = 0.5 + 0.16 * (1.0 - 2.0 * d.streak_share) * 2.2;
    const double edge = std::clamp((s - z) / 0.04, 0.0, 1.0);
    const double along = std::clamp((symptoms_until_mm - u) / 5.0 + 0.5, 0.0, 1.0);
    chl = d.paleness * edge * along;
  }
  LinearRgb rgb;
  for (int c = 0; c < 3; ++c) {
    double col = d.base[c] + (d.chlorotic[c] - d.base[c]) * chl;
    col = col * blotch * fine * vein;
    col += mid * 0.35 * (0.55 - col);  // the midrib is paler
    rgb[c] = col;
  }
  return rgb;
}

LinearRgb clothColour(const SimLeafDraws& d, double x_mm, double y_mm) {
  const double cloth = 0.035 * (0.8 + 0.4 * fbm(d.noise_seed + 23, x_mm / 3, y_mm / 3));
  return {cloth * 1.05, cloth, cloth * 0.95};
}

double lightingGain(const SimLeafDraws& d, double x_mm, double y_mm, double frame_width_mm) {
  return d.gain * (1 + d.gradient * ((x_mm * std::cos(d.gradient_dir_rad) +
                                      y_mm * std::sin(d.gradient_dir_rad)) /
                                     frame_width_mm));
}

LinearRgb applyLighting(const SimLeafDraws& d, const LinearRgb& rgb, double light) {
  return {rgb[0] * light * (1 + d.cast), rgb[1] * light, rgb[2] * light * (1 - d.cast)};
}

double leafMarginWobbleMm(const SimLeafDraws& d, double u_mm) {
  return 0.3 * std::sin(u_mm * 0.9 + fbm(d.noise_seed + 3, u_mm / 20, 0) * 6);
}

void blurChannel(std::vector<float>& img, int w, int h, double sigma) {
  if (sigma < 0.2) return;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<float> k(2 * r + 1);
  float sum = 0;
  for (int i = -r; i <= r; ++i)
    sum += k[i + r] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (auto& v : k) v /= sum;
  // Taps are summed in the same order everywhere (i from -r to r), so the border's clamped
  // loop and the interior's plain one give what one clamped loop would.
  std::vector<float> tmp(img.size());
  for (int y = 0; y < h; ++y) {
    const float* row = img.data() + static_cast<std::size_t>(y) * w;
    float* out = tmp.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      if (x >= r && x + r < w) {
        for (int i = -r; i <= r; ++i) acc += k[i + r] * row[x + i];
      } else {
        for (int i = -r; i <= r; ++i) acc += k[i + r] * row[std::clamp(x + i, 0, w - 1)];
      }
      out[x] = acc;
    }
  }
  std::vector<float> acc(w);
  for (int y = 0; y < h; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int i = -r; i <= r; ++i) {
      const float ki = k[i + r];
      const float* src = tmp.data() + static_cast<std::size_t>(std::clamp(y + i, 0, h - 1)) * w;
      for (int x = 0; x < w; ++x) acc[x] += ki * src[x];
    }
    std::copy(acc.begin(), acc.end(), img.begin() + static_cast<std::ptrdiff_t>(y) * w);
  }
}

std::uint64_t sensorNoiseSeed(const SimLeafAppearance& leaf) {
  return mix(leaf.seed + 99);
}

core::Image8 encodeSensorImage(const std::vector<float>& linear, int w, int h, double noise_sigma,
                               std::uint64_t noise_seed) {
  core::Image8 out = core::Image8::zeros(w, h, 3);
  // sRGB-like encoding through a table; sensor noise from the per-pixel hash (sum of three
  // uniforms, sd 1), both much cheaper than pow() and Box-Muller per sample.
  std::vector<double> encode(4097);
  for (int i = 0; i <= 4096; ++i) encode[i] = std::pow(i / 4096.0, 1 / 2.2) * 255.0;
  for (std::size_t k = 0; k < out.pixels.size(); ++k) {
    const double lin = std::isnan(linear[k]) ? 0.0 : linear[k];  // a bug upstream shows black
    const double srgb = encode[static_cast<std::size_t>(std::clamp(lin, 0.0, 1.0) * 4096.0)];
    const long kk = static_cast<long>(k);
    const double n = (lattice(noise_seed, kk, 0) + lattice(noise_seed, kk, 1) +
                      lattice(noise_seed, kk, 2) - 1.5) *
                     2.0;
    out.pixels[k] =
        static_cast<std::uint8_t>(std::clamp(std::lround(srgb + noise_sigma * n), 0L, 255L));
  }
  return out;
}

}  // namespace phenoarm::devices
