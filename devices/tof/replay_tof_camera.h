// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>

#include "core/session.h"
#include "devices/tof/tof_camera.h"

namespace phenoarm::devices {

/// A TofCamera that plays back the views of a recorded session in acquisition order (and
/// their truth labels when the session has them), e.g. to rerun an acquisition without the
/// camera. It knows nothing about the arm: frame k is view k whatever the pose.
class ReplayTofCamera final : public TofCamera {
 public:
  explicit ReplayTofCamera(std::filesystem::path session_dir);

  /// Loads the session (core::loadSession); fails as it does, naming the folder.
  core::Status open() override;
  /// The next view; NotFound once every view was played (the message says how many).
  core::Result<TofCapture> capture() override;
  /// The recorded "tof" entry, with backend "replay" and the source folder.
  core::DeviceInfo deviceInfo() const override;

  /// Views left to play (0 before open()).
  std::size_t remaining() const;

 private:
  std::filesystem::path dir_;
  std::optional<core::LoadedSession> session_;
  std::size_t next_ = 0;
};

}  // namespace phenoarm::devices
