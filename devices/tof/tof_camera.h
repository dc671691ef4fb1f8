// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

#include "core/result.h"
#include "core/session.h"
#include "core/types.h"

/// The depth-camera interface the acquisition uses; backends: SimTofCamera (renders the
/// simulated station from the pose the arm reached), ReplayTofCamera (a recorded session).
namespace phenoarm::devices {

/// One captured depth frame.
struct TofCapture {
  core::Cloud cloud;  ///< camera (tof) frame, metres; organised 176 x 144 for an SR4000
  /// Per-pixel truth labels, only from a simulated camera (written to truth/).
  std::optional<core::LabelImage> labels;
};

/// A depth camera driven synchronously. All methods must be called from one thread (the
/// acquisition worker). Expected failures are values: Io / Timeout (the camera is gone or
/// silent), Device (it reported an error), NotFound (a replay has no more frames).
class TofCamera {
 public:
  virtual ~TofCamera() = default;

  /// Makes the camera ready to capture; idempotent.
  virtual core::Status open() = 0;
  /// Captures one frame now.
  virtual core::Result<TofCapture> capture() = 0;
  /// The "tof" entry of session.json (model, backend, serial).
  virtual core::DeviceInfo deviceInfo() const = 0;
};

}  // namespace phenoarm::devices
