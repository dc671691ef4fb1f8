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

}  // namespace phenoarm::calib
