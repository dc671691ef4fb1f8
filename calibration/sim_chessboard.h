// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "calibration/chessboard.h"
#include "core/types.h"

namespace phenoarm::calib {

/// Pinhole camera with OpenCV's distortion model (k1 k2 p1 p2 k3), pixels.
struct SimCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};
};

/// The simulated Canon EOS 6D (36 x 24 mm sensor) with a 50 mm lens, downscaled from
/// 5472 x 3648 to 1500 x 1000 px to keep rendering and detection fast: the focal length
/// scales with the pixel pitch (36 mm / 1500 px = 24 um), fx = fy = 50 / 0.024 = 2083.3 px.
/// A slightly off-centre principal point and mild barrel distortion, as a real lens has.
SimCamera eos6dSimCamera();

/// Image effects of renderChessboard.
struct ChessboardRenderParams {
  int supersample = 2;         ///< samples per pixel along each axis (antialiasing)
  double blur_sigma_px = 0.7;  ///< Gaussian blur (defocus, lens softness); 0 for none
  double noise_sigma = 2.0;    ///< Gaussian sensor noise, grey levels
  double black = 30, white = 220, background = 110;  ///< grey levels of squares and table
  std::uint64_t seed = 1;                            ///< noise seed
};

/// Renders the board seen by the camera at T_dslr_board as an 8-bit grey image, by inverse
/// mapping: each sub-pixel is undistorted to a ray (fixed-point iteration of OpenCV's model),
/// intersected with the board plane and coloured by the square it hits. Outside the board
/// and its white margin the table is a flat grey. Then blur and noise. Deterministic per seed.
cv::Mat renderChessboard(const ChessboardSpec& board, const core::Pose& T_dslr_board,
                         const SimCamera& camera, const ChessboardRenderParams& params = {});

}  // namespace phenoarm::calib
