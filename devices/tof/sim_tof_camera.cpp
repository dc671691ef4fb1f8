// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/tof/sim_tof_camera.h"

#include <utility>

namespace phenoarm::devices {

namespace {

/// splitmix64: decorrelates per-frame seeds derived from one camera seed.
std::uint64_t frameSeed(std::uint64_t seed, std::uint64_t frame) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (frame + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

SimTofCamera::SimTofCamera(const sim::Mesh& world_base, FlangePoseSource flange_pose,
                           SimTofOptions options)
    : camera_(std::make_unique<sim::TofCameraSim>(world_base, options.camera)),
      flange_pose_(std::move(flange_pose)),
      opt_(std::move(options)) {}

core::Result<TofCapture> SimTofCamera::capture() {
  const int n = ++captures_;
  if (opt_.fail_at_capture == n)
    return core::makeError(core::ErrorCode::Device,
                           "The simulated ToF camera failed capture " + std::to_string(n) +
                               " (injected fault); check the camera and capture again.");
  auto T_base_flange = flange_pose_();
  if (!T_base_flange)
    return core::makeError(core::ErrorCode::Device,
                           "The simulated ToF camera cannot tell where the arm stands, so it "
                           "cannot render a frame: " +
                               T_base_flange.error().message);
  sim::TofFrame frame = camera_->render(*T_base_flange * opt_.T_flange_tof,
                                        frameSeed(opt_.seed, static_cast<std::uint64_t>(n - 1)));
  TofCapture out;
  out.cloud = std::move(frame.cloud);
  out.labels = std::move(frame.labels);
  return out;
}

core::DeviceInfo SimTofCamera::deviceInfo() const {
  return {{"model", "SR4000"}, {"backend", "sim"}, {"serial", ""}};
}

}  // namespace phenoarm::devices
