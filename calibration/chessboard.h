// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace phenoarm::calib {

/// A printed chessboard target. Board frame: origin at the first inner corner, x along the
/// `inner_cols` direction, y along the rows, z out of the printed face's back (so a camera
/// seeing the face looks along +z of the board, as OpenCV's board frame). Inner corner (c, r)
/// is at (c * square_m, r * square_m, 0). The squares run from -1 to inner_cols (x) and -1 to
/// inner_rows (y) in square units; the square at (-1, -1) is black. With inner_cols + inner_rows
/// odd (9 x 6) the two ends of the corner list differ in colour, which fixes the corner order.
struct ChessboardSpec {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_m = 0.025;
  double margin_squares = 1.0;  ///< white border around the squares, in squares

  /// The inner corners in the board frame (metres), row by row, as findChessboardCorners lists
  /// them.
  std::vector<cv::Point3f> objectPoints() const;
  /// Empty when the board can be used; otherwise why not and what to give instead (`example`
  /// names a good corner count, e.g. "9 x 6").
  std::string unusableBecause(const std::string& example) const;
  /// The board centre in the board frame (metres).
  cv::Point3d centre() const {
    return {0.5 * (inner_cols - 1) * square_m, 0.5 * (inner_rows - 1) * square_m, 0.0};
  }
};

}  // namespace phenoarm::calib
