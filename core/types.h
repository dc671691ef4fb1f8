// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

namespace phenoarm::core {

/// The one pose type: a rigid transform, named T_to_from (p_to = T_to_from * p_from).
/// Translation in metres.
using Pose = Eigen::Isometry3d;

/// One depth-camera sample: position in the camera (tof) frame in metres,
/// amplitude in sensor units, confidence 0 (none) .. 1 (full).
/// An invalid pixel holds NaN in x, y and z.
struct TofPoint {
  float x = std::numeric_limits<float>::quiet_NaN();
  float y = std::numeric_limits<float>::quiet_NaN();
  float z = std::numeric_limits<float>::quiet_NaN();
  float amplitude = 0.0f;
  float confidence = 0.0f;

  bool valid() const { return x == x && y == y && z == z; }
};

/// The one cloud type: an organised (height > 1) or unorganised (height == 1) set of points,
/// row by row from the top-left pixel, as in views/view_NN.pcd.
struct Cloud {
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::vector<TofPoint> points;  ///< width * height entries
  /// False when the source file had no amplitude/confidence fields (unorganised sensors).
  bool has_amplitude = true;

  bool isOrganised() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  const TofPoint& at(std::uint32_t col, std::uint32_t row) const { return points[row * width + col]; }
  TofPoint& at(std::uint32_t col, std::uint32_t row) { return points[row * width + col]; }
};

/// Organ labels, as in truth/view_NN_labels.pcd and results/segmented.pcd.
constexpr std::uint32_t kLabelBackground = 0;  ///< table, pot, soil, wall, noise
constexpr std::uint32_t kLabelStem = 1;
constexpr std::uint32_t kLabelLeafBase = 100;  ///< leaf k (1-based, bottom to top) is 100 + k
inline constexpr std::uint32_t leafLabel(int k) { return kLabelLeafBase + static_cast<std::uint32_t>(k); }
inline constexpr bool isLeafLabel(std::uint32_t label) { return label > kLabelLeafBase; }

/// A per-pixel (or per-point) label image with the layout of the cloud it describes.
struct LabelImage {
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::vector<std::uint32_t> labels;
};

/// A point with an organ label, in the base frame (results/segmented.pcd).
struct LabelledPoint {
  float x = 0, y = 0, z = 0;
  std::uint32_t label = kLabelBackground;
};

/// An unorganised labelled cloud.
using LabelledCloud = std::vector<LabelledPoint>;

}  // namespace phenoarm::core
