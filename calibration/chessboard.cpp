// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/chessboard.h"

namespace phenoarm::calib {

std::vector<cv::Point3f> ChessboardSpec::objectPoints() const {
  std::vector<cv::Point3f> pts;
  pts.reserve(static_cast<std::size_t>(inner_cols * inner_rows));
  for (int r = 0; r < inner_rows; ++r) {
    for (int c = 0; c < inner_cols; ++c) {
      pts.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.0f);
    }
  }
  return pts;
}

std::string ChessboardSpec::unusableBecause(const std::string& example) const {
  if (inner_cols >= 3 && inner_rows >= 3 && (inner_cols + inner_rows) % 2 == 1 && square_m > 0) return {};
  return "chessboard " + std::to_string(inner_cols) + " x " + std::to_string(inner_rows) +
         " inner corners cannot be used: give at least 3 x 3 corners, one count odd and one even (e.g. " +
         example + ") so the corner order is unambiguous, and a positive square size";
}

}  // namespace phenoarm::calib
