// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/dslr_hand_eye.h"

#include "core/pose.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace phenoarm::calib {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

cv::Mat toGrey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

double meanAround(const cv::Mat& grey, cv::Point2f centre, float radius) {
  const int r = std::max(1, static_cast<int>(radius));
  const cv::Rect box(static_cast<int>(centre.x) - r, static_cast<int>(centre.y) - r, 2 * r + 1,
                     2 * r + 1);
  const cv::Rect clipped = box & cv::Rect(0, 0, grey.cols, grey.rows);
  if (clipped.area() == 0) return 128.0;
  return cv::mean(grey(clipped))[0];
}

core::Pose poseFromRt(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(R, r);
  cv::cv2eigen(tvec, t);
  core::Pose T = core::Pose::Identity();
  T.linear() = r;
  T.translation() = t;
  return T;
}

struct HandEyeInput {
  std::vector<cv::Mat> R_base_flange, t_base_flange, R_dslr_board, t_dslr_board;
};

// A fresh cv::Mat per call: eigen2cv writes into an existing buffer of the right size, which
// would overwrite matrices already pushed if a Mat were reused.
cv::Mat toCv(const Eigen::Matrix3d& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}
cv::Mat toCv(const Eigen::Vector3d& v) {
  cv::Mat out;
  cv::eigen2cv(v, out);
  return out;
}

void push(HandEyeInput& in, const core::Pose& T_base_flange, const core::Pose& T_dslr_board) {
  in.R_base_flange.push_back(toCv(Eigen::Matrix3d(T_base_flange.linear())));
  in.t_base_flange.push_back(toCv(Eigen::Vector3d(T_base_flange.translation())));
  in.R_dslr_board.push_back(toCv(Eigen::Matrix3d(T_dslr_board.linear())));
  in.t_dslr_board.push_back(toCv(Eigen::Vector3d(T_dslr_board.translation())));
}

core::Pose solveHandEye(const HandEyeInput& in, cv::HandEyeCalibrationMethod method) {
  cv::Mat R, t;
  cv::calibrateHandEye(in.R_base_flange, in.t_base_flange, in.R_dslr_board, in.t_dslr_board, R, t,
                       method);
  Eigen::Matrix3d r;
  Eigen::Vector3d tv;
  cv::cv2eigen(R, r);
  cv::cv2eigen(t, tv);
  core::Pose X = core::Pose::Identity();
  X.linear() = r;
  X.translation() = tv;
  return X;
}

// Board-centre distance (m) and rotation angle (rad) between two board poses.
std::pair<double, double> boardPoseDifference(const core::Pose& a, const core::Pose& b,
                                              const Eigen::Vector3d& centre) {
  const double dt = (a * centre - b * centre).norm();
  const double dr = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return {dt, dr};
}

// Solves AX = XB with one method and its residuals; throws cv::Exception when OpenCV does.
void solveMethod(HandEyeMethodResult& r, cv::HandEyeCalibrationMethod method,
                 const HandEyeInput& all, const std::vector<core::Pose>& arm,
                 const std::vector<core::Pose>& T_dslr_board, const Eigen::Vector3d& centre) {
  const std::size_t n = arm.size();
  const auto start = std::chrono::steady_clock::now();
  r.T_flange_dslr = solveHandEye(all, method);
  r.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!r.T_flange_dslr.matrix().allFinite()) {
    r.failure = "non-finite result";
    return;
  }
  std::vector<core::Pose> boards;
  for (std::size_t i = 0; i < n; ++i) boards.push_back(arm[i] * r.T_flange_dslr * T_dslr_board[i]);
  const core::Pose mean = core::meanRigidPose(boards);
  double st = 0, sr = 0, lt = 0, lr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [dt, dr] = boardPoseDifference(boards[i], mean, centre);
    st += dt * dt;
    sr += dr * dr;
    HandEyeInput rest;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) push(rest, arm[j], T_dslr_board[j]);
    }
    const core::Pose X = solveHandEye(rest, method);
    std::vector<core::Pose> others;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) others.push_back(arm[j] * X * T_dslr_board[j]);
    }
    const auto [lt_i, lr_i] =
        boardPoseDifference(arm[i] * X * T_dslr_board[i], core::meanRigidPose(others), centre);
    lt += lt_i * lt_i;
    lr += lr_i * lr_i;
  }
  const double dn = static_cast<double>(n);
  r.spread_translation_rms_mm = std::sqrt(st / dn) * 1e3;
  r.spread_rotation_rms_deg = std::sqrt(sr / dn) * kRadToDeg;
  r.loo_translation_rms_mm = std::sqrt(lt / dn) * 1e3;
  r.loo_rotation_rms_deg = std::sqrt(lr / dn) * kRadToDeg;
}

}  // namespace

double laplacianVariance(const cv::Mat& image) {
  cv::Mat lap;
  cv::Laplacian(toGrey(image), lap, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0] * stddev[0];
}

std::vector<cv::Point2f> detectBoardCorners(const cv::Mat& image, const ChessboardSpec& board) {
  const cv::Mat grey = toGrey(image);
  const cv::Size pattern(board.inner_cols, board.inner_rows);
  std::vector<cv::Point2f> corners;
  const int flags =
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(grey, pattern, corners, flags)) return {};
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  // findChessboardCorners may list the corners from either end; the end whose outer diagonal
  // square is black comes first (ChessboardSpec).
  const std::size_t n = corners.size(), step = static_cast<std::size_t>(board.inner_cols) + 1;
  const cv::Point2f first = corners[0] + 0.5f * (corners[0] - corners[step]);
  const cv::Point2f last = corners[n - 1] + 0.5f * (corners[n - 1] - corners[n - 1 - step]);
  const float radius = 0.15f * static_cast<float>(cv::norm(corners[0] - corners[step]));
  if (meanAround(grey, first, radius) > meanAround(grey, last, radius))
    std::reverse(corners.begin(), corners.end());
  return corners;
}

MountingCalibration DslrHandEyeResult::bestMounting(const std::string& date) const {
  MountingCalibration m;
  const HandEyeMethodResult& r = methods.at(best);
  m.T_flange_sensor = r.T_flange_dslr;
  m.method = "hand_eye_" + r.method;
  m.date = date;
  m.residuals = {{"loo_translation_rms_mm", r.loo_translation_rms_mm},
                 {"loo_rotation_rms_deg", r.loo_rotation_rms_deg},
                 {"reprojection_rms_px", reprojection_rms_px},
                 {"images_used", static_cast<double>(used.size())}};
  return m;
}

core::Result<DslrHandEyeResult> calibrateDslrHandEye(const std::vector<BoardImage>& images,
                                                     const DslrHandEyeParams& params) {
  const ChessboardSpec& board = params.board;
  if (const std::string why = board.unusableBecause("9 x 6"); !why.empty())
    return core::makeError(core::ErrorCode::InvalidInput, why);
  DslrHandEyeResult result;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<core::Pose> arm;
  cv::Size size;
  for (const BoardImage& im : images) {
    if (im.image.empty()) {
      result.skipped.push_back({im.name, "empty image"});
      continue;
    }
    if (im.image.depth() != CV_8U) {
      result.skipped.push_back({im.name, "not an 8-bit image"});
      continue;
    }
    if (!size.empty() && im.image.size() != size) {
      result.skipped.push_back({im.name, "image size differs from the first usable image's"});
      continue;
    }
    const double sharpness = laplacianVariance(im.image);
    if (sharpness < params.min_laplacian_variance) {
      result.skipped.push_back({im.name, "too blurred (variance of Laplacian " +
                                             std::to_string(sharpness) + " < " +
                                             std::to_string(params.min_laplacian_variance) + ")"});
      continue;
    }
    std::vector<cv::Point2f> corners = detectBoardCorners(im.image, params.board);
    if (corners.empty()) {
      result.skipped.push_back({im.name, "board not found"});
      continue;
    }
    size = im.image.size();
    image_points.push_back(std::move(corners));
    arm.push_back(im.T_base_flange);
    result.used.push_back(im.name);
  }
  if (image_points.size() < 3) {
    std::string list;
    for (const SkippedImage& s : result.skipped) list += "\n  " + s.name + ": " + s.reason;
    return core::makeError(
        core::ErrorCode::InvalidInput,
        "DSLR calibration needs at least 3 images with the board found (10 or more "
        "recommended), got " +
            std::to_string(image_points.size()) + "; skipped:" + list);
  }
  if (core::Status s = checkPoseSet(arm, params.pose_check); !s) return s.error();

  const std::vector<cv::Point3f> board_points = params.board.objectPoints();
  const std::vector<std::vector<cv::Point3f>> object_points(image_points.size(), board_points);
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  result.reprojection_rms_px =
      cv::calibrateCamera(object_points, image_points, size, K, dist, rvecs, tvecs);
  DslrIntrinsics& k = result.intrinsics;
  k.width = size.width;
  k.height = size.height;
  k.fx = K.at<double>(0, 0);
  k.fy = K.at<double>(1, 1);
  k.cx = K.at<double>(0, 2);
  k.cy = K.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) k.distortion[static_cast<std::size_t>(i)] = dist.at<double>(i);
  k.method = "calibrate_camera";
  k.residuals = {{"reprojection_rms_px", result.reprojection_rms_px}};

  HandEyeInput all;
  for (std::size_t i = 0; i < image_points.size(); ++i) {
    cv::solvePnP(board_points, image_points[i], K, dist, rvecs[i], tvecs[i], true,
                 cv::SOLVEPNP_ITERATIVE);
    result.T_dslr_board.push_back(poseFromRt(rvecs[i], tvecs[i]));
    push(all, arm[i], result.T_dslr_board.back());
  }

  const cv::Point3d c = params.board.centre();
  const Eigen::Vector3d centre(c.x, c.y, c.z);
  const std::pair<cv::HandEyeCalibrationMethod, const char*> methods[] = {
      {cv::CALIB_HAND_EYE_TSAI, "tsai"},
      {cv::CALIB_HAND_EYE_PARK, "park"},
      {cv::CALIB_HAND_EYE_HORAUD, "horaud"},
      {cv::CALIB_HAND_EYE_ANDREFF, "andreff"},
      {cv::CALIB_HAND_EYE_DANIILIDIS, "daniilidis"}};
  for (const auto& [method, name] : methods) {
    HandEyeMethodResult r;
    r.method = name;
    try {
      solveMethod(r, method, all, arm, result.T_dslr_board, centre);
    } catch (const cv::Exception& e) {
      // OpenCV 4.6 (Debian 12) ANDREFF can fail on good data (opencv/opencv#17986, #24871;
      // fixed by #24897 in later releases): keep the other methods' results.
      r.failure = e.what();
    }
    result.methods.push_back(r);
  }
  // A rotation error moves what the camera sees by the angle times the working distance, so the
  // score adds that displacement to the translation residual.
  double distance_mm = 0;
  for (const core::Pose& T : result.T_dslr_board) distance_mm += (T * centre).norm() * 1e3;
  distance_mm /= static_cast<double>(result.T_dslr_board.size());
  const auto score = [&](const HandEyeMethodResult& m) {
    return m.loo_translation_rms_mm + m.loo_rotation_rms_deg / kRadToDeg * distance_mm;
  };
  bool any = false;
  for (std::size_t i = 0; i < result.methods.size(); ++i) {
    const HandEyeMethodResult& m = result.methods[i];
    if (!m.failure.empty() || !std::isfinite(score(m))) continue;
    if (!any || score(m) < score(result.methods[result.best])) result.best = i;
    any = true;
  }
  if (!any) {
    return core::makeError(core::ErrorCode::InvalidInput,
                           "no hand-eye method solved (first: " + result.methods.front().failure +
                               "); add poses tilted by 15-30 degrees about different axes");
  }
  return result;
}

}  // namespace phenoarm::calib
