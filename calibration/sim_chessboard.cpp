// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/sim_chessboard.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace phenoarm::calib {

SimCamera eos6dSimCamera() {
  SimCamera c;
  c.width = 1500;
  c.height = 1000;
  c.fx = c.fy = 50.0 / (36.0 / 1500.0);
  c.cx = 756.3;
  c.cy = 494.8;
  c.distortion = {-0.08, 0.06, 2e-4, -3e-4, 0.0};
  return c;
}

namespace {

// Normalised undistorted coordinates of a distorted normalised point (x, y); the fixed-point
// iteration cv::undistortPoints uses, 8 steps: each shrinks the error by ~|3 k1 r^2| < 0.05 for
// this lens, far below 1e-6 px.
void undistort(const std::array<double, 5>& d, double xd, double yd, double& x, double& y) {
  x = xd;
  y = yd;
  for (int it = 0; it < 8; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
    const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
}

}  // namespace

cv::Mat renderChessboard(const ChessboardSpec& board, const core::Pose& T_dslr_board,
                         const SimCamera& cam, const ChessboardRenderParams& p) {
  cv::Mat img(cam.height, cam.width, CV_32F);
  const Eigen::Matrix3d R = T_dslr_board.linear();
  const Eigen::Vector3d t = T_dslr_board.translation();
  const Eigen::Vector3d n = R.col(2);
  const double n_dot_t = n.dot(t);
  const int ss = std::max(1, p.supersample);
  const double lo_x = -1.0 - board.margin_squares, hi_x = board.inner_cols + board.margin_squares;
  const double lo_y = -1.0 - board.margin_squares, hi_y = board.inner_rows + board.margin_squares;

  cv::parallel_for_(cv::Range(0, cam.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* out = img.ptr<float>(v);
      for (int u = 0; u < cam.width; ++u) {
        double sum = 0;
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            // Pixel centres are at integer coordinates (OpenCV's convention).
            const double pu = u - 0.5 + (sx + 0.5) / ss, pv = v - 0.5 + (sy + 0.5) / ss;
            double x, y;
            undistort(cam.distortion, (pu - cam.cx) / cam.fx, (pv - cam.cy) / cam.fy, x, y);
            const Eigen::Vector3d ray(x, y, 1.0);
            const double denom = n.dot(ray);
            double grey = p.background;
            if (std::abs(denom) > 1e-12 && n_dot_t / denom > 0) {
              const Eigen::Vector3d q =
                  R.transpose() * (ray * (n_dot_t / denom) - t) / board.square_m;
              if (q.x() >= lo_x && q.x() < hi_x && q.y() >= lo_y && q.y() < hi_y) {
                grey = p.white;
                if (q.x() >= -1 && q.x() < board.inner_cols && q.y() >= -1 &&
                    q.y() < board.inner_rows) {
                  const long i = static_cast<long>(std::floor(q.x())),
                             j = static_cast<long>(std::floor(q.y()));
                  if ((i + j) % 2 == 0) grey = p.black;  // (-1, -1) is black
                }
              }
            }
            sum += grey;
          }
        }
        out[u] = static_cast<float>(sum / (ss * ss));
      }
    }
  });
  if (p.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), p.blur_sigma_px);
  if (p.noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_32F);
    cv::RNG rng(p.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, p.noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);  // rounds and saturates to 0..255
  return out;
}

}  // namespace phenoarm::calib
