// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "devices/dslr/dslr.h"
#include "devices/dslr/sim_plant_surface.h"

namespace phenoarm::devices {

/// What each pixel of a simulated DSLR image sees: the nearest surface along its ray.
struct SimPlantFrame {
  int width = 0, height = 0;
  /// Per pixel (row-major): depth along the optical axis (camera z), metres; +inf where
  /// no surface is hit.
  std::vector<float> depth;
  std::vector<std::uint32_t> label;          ///< core::kLabelBackground where nothing is hit
  std::vector<Eigen::Vector2f> surface_mm;   ///< SimPlantSurface::surface_mm, interpolated
  std::vector<Eigen::Vector3f> normal_dslr;  ///< unit surface normal in the camera frame
};

/// Nearest camera distance (depth) a triangle may have to be drawn: triangles with a vertex
/// closer are left out, not clipped (nothing of the plant comes that close to the lens
/// without the keep-out having stopped the arm).
constexpr double kSimDslrNearM = 0.02;

/// Draws `surface` as the pinhole camera T_dslr_base (camera z along the optical axis, x to
/// the image right, y down) with intrinsics K sees it: triangles projected and filled with a
/// z-buffer, pixel (x, y) sampling the ray through its centre, attributes interpolated
/// perspective-correctly. Cost: one pass over the triangles plus the pixels they cover.
SimPlantFrame rasterizeSimPlant(const SimPlantSurface& surface, const core::Pose& T_dslr_base,
                                const DslrIntrinsics& K);

}  // namespace phenoarm::devices
