// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/types.h"
#include "devices/sim/mesh.h"

namespace phenoarm::devices::sim {

/// A flat printed chessboard as the ToF camera sees it: squares alternate in reflectivity, so
/// the amplitude image shows the pattern. Same board frame as calib::ChessboardSpec (origin at
/// the first inner corner, x along the columns, y along the rows, the square at (-1, -1) dark,
/// the face seen from -z).
struct ChessboardMeshParams {
  int inner_cols = 5;
  int inner_rows = 4;
  double square_m = 0.05;
  double margin_squares = 0.5;       ///< light border around the squares, in squares
  float dark_reflectivity = 0.12f;   ///< matte black print
  float light_reflectivity = 0.85f;  ///< white paper
};

/// The board's squares and margin as triangles in the base frame (two per square, four margin
/// strips), labelled background. Empty for a board without corners or squares.
Mesh buildChessboardMesh(const ChessboardMeshParams& params, const core::Pose& T_base_board);

}  // namespace phenoarm::devices::sim
