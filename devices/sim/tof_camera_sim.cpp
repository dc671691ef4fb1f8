// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/tof_camera_sim.h"

#include "core/units.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "devices/sim/ray_caster.h"

namespace phenoarm::devices::sim {

using core::kPi;

namespace {

// Sub-rays start a hair in front of the lens so a surface touching the camera does not hit
// at t = 0.
constexpr float kRayStart = 1e-4f;

// The SplitMix64 output function: a bijective 64-bit mix.
std::uint64_t splitMix64(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Each pixel draws from its own SplitMix64 stream (Steele, Lea & Flood 2014), seeded from
// (seed, pixel index): pixels are independent of render order, so rows could run in
// parallel. std::mt19937_64 was the first choice, but seeding its 2.5 kB state per pixel cost
// ~90 ms a frame, as much as the ray casting. Uniform and Gaussian are derived here because
// the standard library's distributions differ between implementations.
class PixelRandom {
 public:
  PixelRandom(std::uint64_t seed, std::uint64_t pixel)
      : state_(splitMix64(seed ^ splitMix64(pixel + 0x632BE59BD9B4E019ull))) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return splitMix64(state_);
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Standard normal (Box-Muller; the second value is dropped to keep the draw count fixed).
  double gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1], so the log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::uint64_t state_;
};

// Amplitude per label within one pixel; at most subsamples^2 distinct entries.
class LabelVotes {
 public:
  void add(std::uint32_t label, double amplitude) {
    for (auto& [l, a] : votes_) {
      if (l == label) {
        a += amplitude;
        return;
      }
    }
    votes_.emplace_back(label, amplitude);
  }
  std::uint32_t winner() const {
    std::uint32_t best = core::kLabelBackground;
    double best_a = 0.0;
    for (const auto& [l, a] : votes_) {
      if (a > best_a) {
        best = l;
        best_a = a;
      }
    }
    return best;
  }
  void clear() { votes_.clear(); }

 private:
  std::vector<std::pair<std::uint32_t, double>> votes_;
};

}  // namespace

double rangeNoiseSigma(const TofCameraParams& params, double range_m, double amplitude) {
  double sigma =
      params.noise_sigma_at_1m_m * std::pow(std::max(range_m, 0.0), params.noise_exponent);
  if (params.noise_amplitude_reference > 0.0 && amplitude > 0.0 &&
      amplitude < params.noise_amplitude_reference)
    sigma *= std::sqrt(params.noise_amplitude_reference / amplitude);
  return sigma;
}

struct TofCameraSim::Impl {
  explicit Impl(const Mesh& mesh) : caster(mesh) {
    const std::size_t n = mesh.triangles.size();
    // A mesh with missing per-triangle attributes renders as background at full reflectivity
    // rather than reading past the end.
    labels.assign(n, core::kLabelBackground);
    reflectivity.assign(n, 1.0f);
    std::copy_n(mesh.labels.begin(), std::min(n, mesh.labels.size()), labels.begin());
    std::copy_n(mesh.reflectivity.begin(), std::min(n, mesh.reflectivity.size()),
                reflectivity.begin());
  }

  RayCaster caster;
  std::vector<std::uint32_t> labels;
  std::vector<float> reflectivity;
};

TofCameraSim::TofCameraSim(const Mesh& mesh_base, TofCameraParams params)
    : impl_(std::make_unique<Impl>(mesh_base)), params_(std::move(params)) {}

TofCameraSim::~TofCameraSim() = default;

TofFrame TofCameraSim::render(const core::Pose& T_base_tof, std::uint64_t seed) const {
  const TofCameraParams& p = params_;
  const int w = std::max(p.width, 0);
  const int h = std::max(p.height, 0);
  const int s = std::max(p.subsamples, 1);
  const double fx = 0.5 * w / std::tan(0.5 * p.hfov_deg * kPi / 180.0);
  const double fy = 0.5 * h / std::tan(0.5 * p.vfov_deg * kPi / 180.0);
  const double cx = 0.5 * w;
  const double cy = 0.5 * h;
  // Phase per metre of range: 4 pi f_mod / c with f_mod = c / (2 R_amb).
  const double ambiguity = p.max_range_m;
  const double phase_per_m = 2.0 * kPi / ambiguity;
  const double n_rays = static_cast<double>(s) * s;

  const Eigen::Matrix3f R = T_base_tof.rotation().cast<float>();
  const Eigen::Vector3f origin = T_base_tof.translation().cast<float>();

  TofFrame frame;
  frame.cloud.width = static_cast<std::uint32_t>(w);
  frame.cloud.height = static_cast<std::uint32_t>(h);
  frame.cloud.has_amplitude = true;
  frame.cloud.points.assign(static_cast<std::size_t>(w) * h, core::TofPoint{});
  frame.labels.width = frame.cloud.width;
  frame.labels.height = frame.cloud.height;
  frame.labels.labels.assign(frame.cloud.points.size(), core::kLabelBackground);

  LabelVotes votes;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const std::size_t index = static_cast<std::size_t>(row) * w + col;
      PixelRandom rng(seed, index);
      votes.clear();
      double re = 0.0, im = 0.0;                        // phasor sum
      double sum_a = 0.0, sum_ad = 0.0, sum_ad2 = 0.0;  // for the range spread
      for (int sy = 0; sy < s; ++sy) {
        for (int sx = 0; sx < s; ++sx) {
          // Stratified: one jittered sample in each cell of an s x s grid over the pixel.
          const double u = col + (sx + rng.uniform()) / s;
          const double v = row + (sy + rng.uniform()) / s;
          const Eigen::Vector3f dir_tof =
              Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized().cast<float>();
          const Eigen::Vector3f dir = R * dir_tof;
          const std::optional<RayHit> hit = impl_->caster.intersect(origin, dir, kRayStart);
          if (!hit) continue;
          const double d = hit->distance;
          const double cos_incidence = std::abs(static_cast<double>(hit->normal.dot(dir)));
          const double a =
              p.amplitude_at_1m * impl_->reflectivity[hit->triangle] * cos_incidence / (d * d);
          if (!(a > 0.0)) continue;
          re += a * std::cos(phase_per_m * d);
          im += a * std::sin(phase_per_m * d);
          sum_a += a;
          sum_ad += a * d;
          sum_ad2 += a * d * d;
          votes.add(impl_->labels[hit->triangle], a);
        }
      }
      frame.labels.labels[index] = votes.winner();
      // Drawn for every pixel, so whether a pixel is valid never shifts another's noise.
      const double noise = rng.gaussian();

      const double amplitude = std::hypot(re, im) / n_rays;
      if (!(amplitude >= p.amplitude_threshold) || amplitude <= 0.0) continue;
      double phase = std::atan2(im, re);
      if (phase < 0.0) phase += 2.0 * kPi;
      const double true_range = phase / phase_per_m;
      const double range =
          true_range + p.range_bias_m + rangeNoiseSigma(p, true_range, amplitude) * noise;
      if (!(range >= p.min_range_m && range <= p.max_range_m)) continue;

      const Eigen::Vector3d centre =
          Eigen::Vector3d((col + 0.5 - cx) / fx, (row + 0.5 - cy) / fy, 1.0).normalized();
      const double mean_d = sum_ad / sum_a;
      const double spread = std::sqrt(std::max(0.0, sum_ad2 / sum_a - mean_d * mean_d));
      const double c_amp = 1.0 - std::exp(-amplitude / p.confidence_amplitude_scale);
      const double spread_ratio = spread / p.confidence_range_spread_m;
      const double c_mix = 1.0 / (1.0 + spread_ratio * spread_ratio);

      core::TofPoint& pt = frame.cloud.points[index];
      pt.x = static_cast<float>(centre.x() * range);
      pt.y = static_cast<float>(centre.y() * range);
      pt.z = static_cast<float>(centre.z() * range);
      pt.amplitude = static_cast<float>(amplitude);
      pt.confidence = static_cast<float>(std::clamp(c_amp * c_mix, 0.0, 1.0));
    }
  }
  return frame;
}

}  // namespace phenoarm::devices::sim
