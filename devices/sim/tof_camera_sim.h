// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <memory>

#include "core/types.h"
#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// A virtual SR4000-class time-of-flight camera. Frame convention (tof): +z along the
/// optical axis, +x to the image right, +y to the image bottom. Pinhole model with
/// fx = (width / 2) / tan(hfov / 2), fy likewise, principal point at the image centre and pixel
/// centres at (col + 0.5, row + 0.5).
struct TofCameraParams {
  int width = 176;         ///< pixels (SR4000: 176 x 144)
  int height = 144;        ///< pixels
  double hfov_deg = 43.6;  ///< full horizontal field of view, degrees
  double vfov_deg = 34.6;  ///< full vertical field of view, degrees
  /// Range noise sigma at 1 m (metres); grows with distance as (d / 1 m)^noise_exponent.
  /// See rangeNoiseSigma() for the full formula.
  double noise_sigma_at_1m_m = 0.004;
  double noise_exponent = 1.5;  ///< see noise_sigma_at_1m_m
  /// Weak returns are noisier (shot noise): below this amplitude sigma is multiplied by
  /// sqrt(noise_amplitude_reference / amplitude). 0 turns the amplitude dependence off.
  double noise_amplitude_reference = 1000.0;
  /// Constant range offset added to every measurement (metres), e.g. a calibration error.
  double range_bias_m = 0.0;
  /// Sub-rays per pixel side (n x n rays integrated per pixel for mixed pixels).
  int subsamples = 4;
  double min_range_m = 0.1;  ///< measured ranges below this are dropped (NaN)
  /// Also the ambiguity range: the modulation frequency is c / (2 max_range_m), 30 MHz for
  /// 5 m, and a surface farther than this reads as near (phase wrap), as on the real sensor.
  double max_range_m = 5.0;
  /// Amplitude of a fully reflective surface facing the camera at 1 m (sensor units).
  double amplitude_at_1m = 10000.0;
  /// Pixels whose amplitude falls below this return no measurement (NaN).
  double amplitude_threshold = 50.0;
  /// Confidence falls for weak returns as 1 - exp(-amplitude / confidence_amplitude_scale).
  double confidence_amplitude_scale = 300.0;
  /// ... and for mixed pixels as 1 / (1 + (s / confidence_range_spread_m)^2), s being the
  /// amplitude-weighted standard deviation of the sub-ray ranges in the pixel (metres).
  double confidence_range_spread_m = 0.02;
};

/// Standard deviation (metres) of the range noise of a pixel that measures `range_m` with
/// `amplitude`: noise_sigma_at_1m_m * (range_m / 1 m)^noise_exponent, times
/// sqrt(noise_amplitude_reference / amplitude) when amplitude is below that reference.
double rangeNoiseSigma(const TofCameraParams& params, double range_m, double amplitude);

/// One simulated frame: the organised cloud (camera frame) and the per-pixel truth label
/// (the label whose triangles contribute the largest summed amplitude to the pixel;
/// background where no sub-ray hits anything). The label is kept for pixels that are NaN
/// because they are too weak or out of range, so it also says what the pixel looked at.
struct TofFrame {
  core::Cloud cloud;
  core::LabelImage labels;
};

/// A virtual camera looking at one fixed mesh; building it builds the ray-casting
/// acceleration structure once, so several views render quickly. render() is const and
/// safe to call from several threads at once.
class TofCameraSim {
 public:
  /// Copies what it needs from `mesh_base` (base frame, metres) and builds the BVH;
  /// triangles without a label or reflectivity render as background at reflectivity 1.
  TofCameraSim(const Mesh& mesh_base, TofCameraParams params);
  ~TofCameraSim();
  TofCameraSim(const TofCameraSim&) = delete;
  TofCameraSim& operator=(const TofCameraSim&) = delete;

  /// Renders the mesh from a camera at T_base_tof: each pixel sums the phasors of its
  /// subsamples^2 jittered sub-rays (amplitude reflectivity * cos(incidence) / d^2), so a pixel
  /// straddling two surfaces reads a range between them; then range noise, thresholds and
  /// the radial range along the pixel-centre ray. Invalid pixels hold NaN xyz with amplitude
  /// and confidence 0. Deterministic for a given seed (each pixel draws from its own
  /// generator seeded from (seed, pixel index)). Thread-safe.
  TofFrame render(const core::Pose& T_base_tof, std::uint64_t seed) const;

  /// The parameters the camera was built with.
  const TofCameraParams& params() const { return params_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  TofCameraParams params_;
};

}  // namespace phenoarm::devices::sim
