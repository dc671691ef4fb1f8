// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "devices/sim/mesh.h"
#include "devices/sim/tof_camera_sim.h"
#include "devices/tof/tof_camera.h"

namespace phenoarm::devices {

/// Where the arm's flange really is now, T_base_flange in metres: the simulated controller's
/// own state (MelfaSimServer::pose) in-process, or the pose melfa-sim reports (Arm::readPose).
using FlangePoseSource = std::function<core::Result<core::Pose>()>;

/// How the simulated camera is built and mounted.
struct SimTofOptions {
  sim::TofCameraParams camera;
  /// The true mounting on the flange; the calibration in the session may differ from it.
  core::Pose T_flange_tof = core::Pose::Identity();
  std::uint64_t seed = 1;  ///< frame k draws its noise from (seed, k)
  /// Fault injection for tests: capture number N (1-based) fails with a Device error; 0 = off.
  int fail_at_capture = 0;
};

/// A TofCamera that renders a fixed simulated world (station and plant, base frame) from
/// where the flange stands at the moment of capture, through the true mounting: so a frame
/// shows what the camera would see from the pose the arm really reached, not the commanded
/// one. Deterministic for a given seed and sequence of poses.
class SimTofCamera final : public TofCamera {
 public:
  /// Builds the ray caster over `world_base` once (about 100 ms for a station with a plant).
  SimTofCamera(const sim::Mesh& world_base, FlangePoseSource flange_pose, SimTofOptions options);

  core::Status open() override { return core::Ok{}; }
  /// Asks the pose source, renders, returns the cloud and the truth labels. Fails with Device
  /// when the pose source fails (the message includes its error) or at fail_at_capture.
  core::Result<TofCapture> capture() override;
  core::DeviceInfo deviceInfo() const override;

  /// Frames captured so far (failed captures included).
  int captures() const { return captures_; }

 private:
  std::unique_ptr<sim::TofCameraSim> camera_;
  FlangePoseSource flange_pose_;
  SimTofOptions opt_;
  int captures_ = 0;
};

}  // namespace phenoarm::devices
