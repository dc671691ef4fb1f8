// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/image8.h"
#include "core/result.h"

namespace phenoarm::devices {

/// Pinhole intrinsics of a delivered image, pixels (after any down-scaling).
struct DslrIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0;  ///< focal length in pixels
  double cx = 0, cy = 0;  ///< principal point, pixels
};

/// Ground truth a simulated capture knows (absent for real and replayed images).
struct DslrSimTruth {
  bool infected = false;
  double severity = 0;  ///< 0..1, share and strength of chlorotic streaks
  double extent = 0;    ///< 0..1, share of the visible leaf length, from the base, with symptoms
  std::optional<int> leaf_index;  ///< the simulated plant's leaf in view (SimPlantDslr), 1-based
  /// SimPlantDslr, when the optical axis meets that leaf: lens to the surface along the axis,
  /// metres (the focus distance), and where on the leaf, in its surface coordinates: arc
  /// length along the midrib from the leaf centre (+ towards the tip) and signed arc distance
  /// across the blade from the midrib, metres.
  std::optional<double> axis_depth_m;
  std::optional<double> axis_along_from_centre_m;
  std::optional<double> axis_across_m;
  double leaf_pixel_share = 0;  ///< SimPlantDslr: share of the image showing that leaf
};

/// What came with an image.
struct DslrMetadata {
  std::string camera;          ///< model, e.g. "Canon EOS 6D" or "sim"
  std::string source;          ///< file it was read from or downloaded to; empty for the sim
  std::uint64_t sequence = 0;  ///< captures so far by this device, from 0
  std::optional<DslrIntrinsics> intrinsics;  ///< when known
  std::optional<DslrSimTruth> truth;
};

/// One colour image from the DSLR.
struct DslrImage {
  core::Image8 rgb;  ///< 3 channels, R G B
  DslrMetadata metadata;
};

/// The DSLR, one interface for the gphoto2, sim and replay backends. Synchronous: capture()
/// returns when the image is in memory or fails (Timeout, Device, NotFound) with a message that
/// says what to do. Not thread-safe: one thread owns a device.
class Dslr {
 public:
  virtual ~Dslr() = default;
  /// Takes (or reads) the next image.
  virtual core::Result<DslrImage> capture() = 0;
  /// Backend and device, for logs ("sim", "replay /data/s1/leaf_images").
  virtual std::string describe() const = 0;
};

}  // namespace phenoarm::devices
