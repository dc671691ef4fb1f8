// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/types.h"

class vtkPolyData;

namespace phenoarm::ui {

/// Shape of the wire pyramid drawn for a ToF camera pose.
struct FrustumParams {
  /// Full horizontal and vertical fields of view, degrees: the SR4000's 43.6 x 34.6
  /// (docs/sr4000.md; the simulated camera uses the same).
  double hfov_deg = 43.6;
  double vfov_deg = 34.6;
  /// Depth of the far face along the optical axis, metres: long enough to show where the
  /// camera looked, short enough to stay clear of a plant ~0.7 m away.
  double depth_m = 0.12;
};

/// A camera frustum in the base frame, metres.
struct Frustum {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();  ///< the camera centre
  /// The far corners at tof (x, y, depth) with x = +-depth * tan(hfov / 2),
  /// y = +-depth * tan(vfov / 2), in image order (tof +x right, +y down): top left,
  /// top right, bottom right, bottom left.
  std::array<Eigen::Vector3d, 4> far_corners{};
};

/// The frustum of a ToF camera at `T_base_tof` (tof +z along the optical axis).
Frustum tofFrustum(const core::Pose& T_base_tof, const FrustumParams& params = {});

/// An x/y/z axes triad in the base frame, metres.
struct AxesTriad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> tips{};  ///< origin + length * each axis of the frame
};

/// The axes of the frame at `T_base_frame` (e.g. T_base_flange), each `length_m` long.
AxesTriad poseAxes(const core::Pose& T_base_frame, double length_m);

/// Lines of every frustum (four edges from the apex, four round the far face), each in
/// paletteColour() of its index in `T_base_tof`, as the View colour mode colours its points.
/// Colours are unsigned char RGB point scalars.
vtkSmartPointer<vtkPolyData> makeFrustaPolyData(const std::vector<core::Pose>& T_base_tof,
                                                const FrustumParams& params = {});

/// Lines of the axes triad of every pose, x red, y green, z blue, `length_m` long.
vtkSmartPointer<vtkPolyData> makeAxesPolyData(const std::vector<core::Pose>& T_base_frames,
                                              double length_m);

}  // namespace phenoarm::ui
