// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_board_view.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/imgproc.hpp>

#include "calibration/dslr_hand_eye.h"

namespace phenoarm::calib {

namespace {

// Unit direction of pixel (col, row)'s point, or nullopt when it has none.
std::optional<Eigen::Vector3d> direction(const core::Cloud& c, int col, int row) {
  if (col < 0 || row < 0 || col >= static_cast<int>(c.width) || row >= static_cast<int>(c.height))
    return std::nullopt;
  const core::TofPoint& p = c.at(static_cast<std::uint32_t>(col), static_cast<std::uint32_t>(row));
  if (!p.valid()) return std::nullopt;
  const Eigen::Vector3d d(p.x, p.y, p.z);
  if (!(d.norm() > 0)) return std::nullopt;
  return d.normalized();
}

// Bilinear interpolation of the neighbouring pixels' directions at (u, v); nullopt unless all
// four have a point.
std::optional<Eigen::Vector3d> rayAt(const core::Cloud& c, double u, double v) {
  const int c0 = static_cast<int>(std::floor(u)), r0 = static_cast<int>(std::floor(v));
  const double fu = u - c0, fv = v - r0;
  const auto d00 = direction(c, c0, r0), d10 = direction(c, c0 + 1, r0),
             d01 = direction(c, c0, r0 + 1), d11 = direction(c, c0 + 1, r0 + 1);
  if (!d00 || !d10 || !d01 || !d11) return std::nullopt;
  const Eigen::Vector3d d =
      (1 - fu) * (1 - fv) * *d00 + fu * (1 - fv) * *d10 + (1 - fu) * fv * *d01 + fu * fv * *d11;
  return d.normalized();
}

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  double rms = 0;
};

// Least-squares plane (the smallest principal axis of the points' covariance).
Plane fitPlane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Plane pl;
  pl.normal = eig.eigenvectors().col(0);
  if (pl.normal.dot(mean) > 0) pl.normal = -pl.normal;  // towards the camera at the origin
  pl.offset = -pl.normal.dot(mean);
  double s = 0;
  for (const Eigen::Vector3d& p : pts) s += std::pow(pl.normal.dot(p) + pl.offset, 2);
  pl.rms = std::sqrt(s / static_cast<double>(pts.size()));
  return pl;
}

}  // namespace

core::Result<cv::Mat> amplitudeImage8(const core::Cloud& cloud) {
  if (!cloud.isOrganised() || !cloud.has_amplitude || cloud.points.empty())
    return core::makeError(core::ErrorCode::InvalidInput,
                           "ToF board detection needs an organised frame with amplitudes "
                           "(176 x 144 from the SR4000); this one has none");
  std::vector<float> amps;
  for (const core::TofPoint& p : cloud.points)
    if (p.valid() && p.amplitude > 0) amps.push_back(p.amplitude);
  cv::Mat out(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC1,
              cv::Scalar(0));
  if (amps.empty()) return out;
  const auto q = amps.begin() + static_cast<std::ptrdiff_t>(0.99 * (amps.size() - 1));
  std::nth_element(amps.begin(), q, amps.end());
  const double scale = 240.0 / std::max(*q, 1e-6f);
  for (std::uint32_t r = 0; r < cloud.height; ++r)
    for (std::uint32_t c = 0; c < cloud.width; ++c) {
      const core::TofPoint& p = cloud.at(c, r);
      if (p.valid())
        out.at<std::uint8_t>(static_cast<int>(r), static_cast<int>(c)) =
            cv::saturate_cast<std::uint8_t>(p.amplitude * scale);
    }
  return out;
}

core::Pose fitRigid(const std::vector<Eigen::Vector3d>& model,
                    const std::vector<Eigen::Vector3d>& measured) {
  const double n = static_cast<double>(model.size());
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < model.size(); ++i) {
    cm += model[i];
    cp += measured[i];
  }
  cm /= n;
  cp /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < model.size(); ++i)
    H += (model[i] - cm) * (measured[i] - cp).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  core::Pose T = core::Pose::Identity();
  T.linear() = svd.matrixV() * D * svd.matrixU().transpose();
  T.translation() = cp - T.linear() * cm;
  return T;
}

core::Result<TofBoardView> measureTofBoard(const core::Cloud& cloud, const ChessboardSpec& board,
                                           const TofBoardViewParams& params) {
  auto amp = amplitudeImage8(cloud);
  if (!amp) return amp.error();
  TofBoardView view;
  view.amplitude8 = *amp;
  const int s = std::max(1, params.upsample);
  cv::Mat big;
  cv::resize(view.amplitude8, big, cv::Size(), s, s, cv::INTER_CUBIC);
  const std::vector<cv::Point2f> found = detectBoardCorners(big, board);
  if (found.empty())
    return core::makeError(core::ErrorCode::NotFound,
                           "the board is not found in the amplitude image: keep all its squares "
                           "and some margin in view, 0.6-0.9 m away");
  // cv::resize maps enlarged pixel x to source (x + 0.5) / s - 0.5.
  std::vector<cv::Point2f> px;
  for (const cv::Point2f& p : found)
    px.emplace_back((p.x + 0.5f) / static_cast<float>(s) - 0.5f,
                    (p.y + 0.5f) / static_cast<float>(s) - 0.5f);

  // The board's points: inside the quadrilateral of the outer inner corners, pushed out by half
  // a square (still on the outer squares, clear of the board's edge).
  const int cols = board.inner_cols, rows = board.inner_rows;
  const auto at = [&](int c, int r) { return px[static_cast<std::size_t>(r * cols + c)]; };
  const auto outward = [&](int c, int r, int dc, int dr) {
    const cv::Point2f p = at(c, r);
    return p + 0.5f * (p - at(c + dc, r)) + 0.5f * (p - at(c, r + dr));
  };
  const std::vector<cv::Point2f> quad = {outward(0, 0, 1, 1), outward(cols - 1, 0, -1, 1),
                                         outward(cols - 1, rows - 1, -1, -1),
                                         outward(0, rows - 1, 1, -1)};
  std::vector<Eigen::Vector3d> pts;
  for (std::uint32_t r = 0; r < cloud.height; ++r)
    for (std::uint32_t c = 0; c < cloud.width; ++c) {
      const core::TofPoint& p = cloud.at(c, r);
      if (p.valid() &&
          cv::pointPolygonTest(quad, cv::Point2f(static_cast<float>(c), static_cast<float>(r)),
                               false) > 0)
        pts.emplace_back(p.x, p.y, p.z);
    }
  if (static_cast<int>(pts.size()) < params.min_plane_points)
    return core::makeError(
        core::ErrorCode::InvalidInput,
        "only " + std::to_string(pts.size()) + " valid ToF points on the board (at least " +
            std::to_string(params.min_plane_points) + "); move closer or use a larger board");
  Plane plane = fitPlane(pts);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector3d> kept;
    for (const Eigen::Vector3d& p : pts)
      if (std::abs(plane.normal.dot(p) + plane.offset) <= params.plane_outlier_rms * plane.rms)
        kept.push_back(p);
    if (static_cast<int>(kept.size()) < params.min_plane_points) break;
    pts = std::move(kept);
    plane = fitPlane(pts);
  }
  view.plane_normal_tof = plane.normal;
  view.plane_offset_m = plane.offset;
  view.plane_points = static_cast<int>(pts.size());
  view.plane_rms_mm = plane.rms * 1e3;

  const std::vector<cv::Point3f> object = board.objectPoints();
  std::vector<Eigen::Vector3d> model;
  for (std::size_t i = 0; i < px.size(); ++i) {
    const auto ray = rayAt(cloud, px[i].x, px[i].y);
    if (!ray) continue;
    const double along = plane.normal.dot(*ray);
    if (std::abs(along) < 1e-3) continue;  // grazing: the intersection is ill-conditioned
    view.corners_px.push_back(px[i]);
    view.corner_index.push_back(static_cast<int>(i));
    view.corners_tof.push_back(*ray * (-plane.offset / along));
    model.emplace_back(object[i].x, object[i].y, object[i].z);
  }
  if (view.corners_tof.size() < 6)
    return core::makeError(core::ErrorCode::InvalidInput,
                           "only " + std::to_string(view.corners_tof.size()) +
                               " board corners have valid ToF points around them (at least 6); "
                               "raise the amplitude or bring the board closer");
  view.T_tof_board = fitRigid(model, view.corners_tof);
  double e = 0;
  for (std::size_t i = 0; i < model.size(); ++i)
    e += (view.T_tof_board * model[i] - view.corners_tof[i]).squaredNorm();
  view.corner_fit_rms_mm = std::sqrt(e / static_cast<double>(model.size())) * 1e3;
  return view;
}

}  // namespace phenoarm::calib
