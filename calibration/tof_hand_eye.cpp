// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_hand_eye.h"

#include <cmath>
#include <functional>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "calibration/tof_joint_hand_eye.h"

namespace phenoarm::calib {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

using Subset = std::vector<std::size_t>;
using Solver = std::function<core::Pose(const Subset&)>;

// A fresh cv::Mat per call (eigen2cv would overwrite a reused buffer already pushed).
template <typename M>
cv::Mat toCv(const M& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}

core::Pose openCvHandEye(const std::vector<core::Pose>& arm, const std::vector<core::Pose>& boards,
                         const Subset& subset, cv::HandEyeCalibrationMethod method) {
  std::vector<cv::Mat> Rf, tf, Rb, tb;
  for (std::size_t i : subset) {
    Rf.push_back(toCv(Eigen::Matrix3d(arm[i].linear())));
    tf.push_back(toCv(Eigen::Vector3d(arm[i].translation())));
    Rb.push_back(toCv(Eigen::Matrix3d(boards[i].linear())));
    tb.push_back(toCv(Eigen::Vector3d(boards[i].translation())));
  }
  cv::Mat R, t;
  cv::calibrateHandEye(Rf, tf, Rb, tb, R, t, method);
  Eigen::Matrix3d r;
  Eigen::Vector3d tv;
  cv::cv2eigen(R, r);
  cv::cv2eigen(t, tv);
  core::Pose X = core::Pose::Identity();
  X.linear() = r;
  X.translation() = tv;
  return X;
}

std::pair<double, double> difference(const core::Pose& a, const core::Pose& b,
                                     const Eigen::Vector3d& centre) {
  return {(a * centre - b * centre).norm(),
          Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle()};
}

// Solves with all views and leave-one-out; throws cv::Exception when OpenCV does.
void evaluate(TofHandEyeMethodResult& r, const Solver& solve, const std::vector<core::Pose>& arm,
              const std::vector<core::Pose>& boards, const Eigen::Vector3d& centre) {
  const std::size_t n = arm.size();
  Subset all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  r.T_flange_tof = solve(all);
  if (!r.T_flange_tof.matrix().allFinite()) {
    r.failure = "non-finite result";
    return;
  }
  std::vector<core::Pose> in_base;
  for (std::size_t i = 0; i < n; ++i) in_base.push_back(arm[i] * r.T_flange_tof * boards[i]);
  const core::Pose mean = core::meanRigidPose(in_base);
  double st = 0, sr = 0, lt = 0, lr = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto [dt, dr] = difference(in_base[k], mean, centre);
    st += dt * dt;
    sr += dr * dr;
    Subset rest;
    for (std::size_t j = 0; j < n; ++j)
      if (j != k) rest.push_back(j);
    const core::Pose X = solve(rest);
    std::vector<core::Pose> others;
    for (std::size_t j : rest) others.push_back(arm[j] * X * boards[j]);
    const auto [lt_k, lr_k] = difference(arm[k] * X * boards[k], core::meanRigidPose(others), centre);
    lt += lt_k * lt_k;
    lr += lr_k * lr_k;
  }
  const double dn = static_cast<double>(n);
  r.spread_translation_rms_mm = std::sqrt(st / dn) * 1e3;
  r.spread_rotation_rms_deg = std::sqrt(sr / dn) * kRadToDeg;
  r.loo_translation_rms_mm = std::sqrt(lt / dn) * 1e3;
  r.loo_rotation_rms_deg = std::sqrt(lr / dn) * kRadToDeg;
}

}  // namespace

MountingCalibration TofHandEyeResult::bestMounting(const std::string& date,
                                                   const core::Pose& dimension) const {
  MountingCalibration m;
  const TofHandEyeMethodResult& r = methods.at(best);
  m.T_flange_sensor = r.T_flange_tof;
  m.method = "hand_eye_" + r.method;
  m.date = date;
  m.residuals = {
      {"loo_translation_rms_mm", r.loo_translation_rms_mm},
      {"loo_rotation_rms_deg", r.loo_rotation_rms_deg},
      {"plane_rms_mm", plane_rms_mm},
      {"corner_fit_rms_mm", corner_fit_rms_mm},
      {"views_used", static_cast<double>(used.size())},
      {"vs_dimension_mm", (r.T_flange_tof.translation() - dimension.translation()).norm() * 1e3},
      {"vs_dimension_deg",
       Eigen::AngleAxisd(r.T_flange_tof.linear().transpose() * dimension.linear()).angle() *
           kRadToDeg}};
  return m;
}

core::Result<TofHandEyeResult> calibrateTofHandEye(const std::vector<TofBoardFrame>& frames,
                                                   const TofHandEyeParams& params) {
  const ChessboardSpec& board = params.board;
  if (const std::string why = board.unusableBecause("5 x 4"); !why.empty())
    return core::makeError(core::ErrorCode::InvalidInput, why);
  TofHandEyeResult result;
  std::vector<core::Pose> arm, boards;
  for (const TofBoardFrame& f : frames) {
    auto view = measureTofBoard(f.cloud, board, params.view);
    if (!view) {
      result.skipped.push_back({f.name, view.error().message});
      continue;
    }
    result.used.push_back(f.name);
    arm.push_back(f.T_base_flange);
    boards.push_back(view->T_tof_board);
    result.views.push_back(std::move(*view));
  }
  if (result.views.size() < 3) {
    std::string list;
    for (const TofSkippedFrame& s : result.skipped) list += "\n  " + s.name + ": " + s.reason;
    return core::makeError(core::ErrorCode::InvalidInput,
                           "ToF calibration needs at least 3 frames with the board found (10 or "
                           "more recommended), got " +
                               std::to_string(result.views.size()) + "; skipped:" + list);
  }
  if (core::Status s = checkPoseSet(arm, params.pose_check); !s) return s.error();

  double sq = 0;
  std::size_t corners = 0;
  std::vector<BoardCornerView> corner_views;
  const std::vector<cv::Point3f> object = board.objectPoints();
  for (std::size_t i = 0; i < result.views.size(); ++i) {
    const TofBoardView& v = result.views[i];
    result.plane_rms_mm += v.plane_rms_mm / static_cast<double>(result.views.size());
    sq += v.corner_fit_rms_mm * v.corner_fit_rms_mm * static_cast<double>(v.corners_tof.size());
    corners += v.corners_tof.size();
    BoardCornerView cv_view{arm[i], v.corners_tof, {}};
    for (int j : v.corner_index) {
      const cv::Point3f& m = object[static_cast<std::size_t>(j)];
      cv_view.corners_board.emplace_back(m.x, m.y, m.z);
    }
    corner_views.push_back(std::move(cv_view));
  }
  result.corner_fit_rms_mm = std::sqrt(sq / static_cast<double>(corners));

  const cv::Point3d c = board.centre();
  const Eigen::Vector3d centre(c.x, c.y, c.z);
  double distance_mm = 0;
  for (const core::Pose& T : boards) distance_mm += (T * centre).norm() * 1e3;
  distance_mm /= static_cast<double>(boards.size());
  // A rotation error moves what the camera sees by the angle times the working distance.
  const auto score = [&](const TofHandEyeMethodResult& m) {
    return m.loo_translation_rms_mm + m.loo_rotation_rms_deg / kRadToDeg * distance_mm;
  };
  const std::pair<cv::HandEyeCalibrationMethod, const char*> opencv[] = {
      {cv::CALIB_HAND_EYE_TSAI, "tsai"},
      {cv::CALIB_HAND_EYE_PARK, "park"},
      {cv::CALIB_HAND_EYE_HORAUD, "horaud"},
      {cv::CALIB_HAND_EYE_ANDREFF, "andreff"},
      {cv::CALIB_HAND_EYE_DANIILIDIS, "daniilidis"}};
  bool any = false;
  for (const auto& [method, name] : opencv) {
    TofHandEyeMethodResult r;
    r.method = name;
    try {
      evaluate(
          r, [&, m = method](const Subset& s) { return openCvHandEye(arm, boards, s, m); }, arm,
          boards, centre);
    } catch (const cv::Exception& e) {
      // OpenCV 4.6's ANDREFF can fail on good data (opencv/opencv#17986); keep the others.
      r.failure = e.what();
    }
    result.methods.push_back(r);
    const TofHandEyeMethodResult& added = result.methods.back();
    if (!added.failure.empty() || !std::isfinite(score(added))) continue;
    if (!any || score(added) < score(result.methods[result.best]))
      result.best = result.methods.size() - 1;
    any = true;
  }
  if (!any) {
    return core::makeError(core::ErrorCode::InvalidInput,
                           "no hand-eye method solved (first: " + result.methods.front().failure +
                               "); add poses tilted by 15-30 degrees about different axes");
  }
  // The joint solve starts from the best closed-form mounting; leave-one-out reuses that start
  // (the minimum it converges to does not depend on it).
  const core::Pose X0 = result.methods[result.best].T_flange_tof;
  TofHandEyeMethodResult joint;
  joint.method = "joint";
  evaluate(
      joint,
      [&](const Subset& s) {
        std::vector<BoardCornerView> sub;
        for (std::size_t i : s) sub.push_back(corner_views[i]);
        return solveJointHandEye(sub, X0).T_flange_sensor;
      },
      arm, boards, centre);
  const JointHandEyeResult full = solveJointHandEye(corner_views, X0);
  result.T_base_board = full.T_base_board;
  result.joint_rms_mm = full.rms_mm;
  result.methods.push_back(joint);
  if (joint.failure.empty() && std::isfinite(score(joint)) &&
      score(joint) < score(result.methods[result.best]))
    result.best = result.methods.size() - 1;
  return result;
}

}  // namespace phenoarm::calib
