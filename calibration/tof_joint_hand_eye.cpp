// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/tof_joint_hand_eye.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "calibration/tof_board_view.h"

namespace phenoarm::calib {

namespace {

// Right-multiplied small motion: T * exp([w, v]), with rotation vector w and translation v.
core::Pose perturb(const core::Pose& T, const Eigen::Matrix<double, 6, 1>& d) {
  core::Pose D = core::Pose::Identity();
  const Eigen::Vector3d w = d.head<3>();
  if (w.norm() > 0) D.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  D.translation() = d.tail<3>();
  return T * D;
}

Eigen::VectorXd residuals(const std::vector<BoardCornerView>& views, const core::Pose& X,
                          const core::Pose& B) {
  std::size_t n = 0;
  for (const BoardCornerView& v : views) n += v.corners_sensor.size();
  Eigen::VectorXd r(static_cast<Eigen::Index>(3 * n));
  Eigen::Index k = 0;
  for (const BoardCornerView& v : views) {
    const core::Pose A = v.T_base_flange * X;
    for (std::size_t j = 0; j < v.corners_sensor.size(); ++j, k += 3)
      r.segment<3>(k) = A * v.corners_sensor[j] - B * v.corners_board[j];
  }
  return r;
}

using Vec12 = Eigen::Matrix<double, 12, 1>;

std::pair<core::Pose, core::Pose> apply(const core::Pose& X, const core::Pose& B, const Vec12& d) {
  return {perturb(X, d.head<6>()), perturb(B, d.tail<6>())};
}

}  // namespace

JointHandEyeResult solveJointHandEye(const std::vector<BoardCornerView>& views,
                                     const core::Pose& X0) {
  JointHandEyeResult out;
  core::Pose X = X0;
  // The board where the start mounting puts it: one rigid fit of the model to every view's
  // corners carried into the base frame.
  std::vector<Eigen::Vector3d> model, measured;
  for (const BoardCornerView& v : views) {
    const core::Pose A = v.T_base_flange * X;
    for (std::size_t j = 0; j < v.corners_sensor.size(); ++j) {
      model.push_back(v.corners_board[j]);
      measured.push_back(A * v.corners_sensor[j]);
    }
  }
  out.T_base_board = fitRigid(model, measured);
  core::Pose B = out.T_base_board;
  Eigen::VectorXd r = residuals(views, X, B);
  double cost = r.squaredNorm(), lambda = 1e-3;
  constexpr double kStep = 1e-6;  // rad and m: far below the solution's precision
  for (int it = 0; it < 50; ++it) {
    out.iterations = it + 1;
    Eigen::MatrixXd J(r.size(), 12);
    for (int p = 0; p < 12; ++p) {
      Vec12 d = Vec12::Zero();
      d(p) = kStep;
      const auto [Xp, Bp] = apply(X, B, d);
      const auto [Xm, Bm] = apply(X, B, -d);
      J.col(p) = (residuals(views, Xp, Bp) - residuals(views, Xm, Bm)) / (2 * kStep);
    }
    const Eigen::Matrix<double, 12, 12> JtJ = J.transpose() * J;
    const Vec12 g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 12, 12> A = JtJ;
      A.diagonal() *= 1.0 + lambda;
      const Vec12 step = -A.ldlt().solve(g);
      const auto [Xn, Bn] = apply(X, B, step);
      const Eigen::VectorXd rn = residuals(views, Xn, Bn);
      if (rn.squaredNorm() < cost) {
        const double gain = cost - rn.squaredNorm();
        X = Xn;
        B = Bn;
        r = rn;
        cost = rn.squaredNorm();
        lambda = std::max(lambda / 10, 1e-9);
        improved = true;
        if (step.norm() < 1e-10 || gain < 1e-14 * cost) it = 50;  // converged
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  out.T_flange_sensor = X;
  out.T_base_board = B;
  out.rms_mm = std::sqrt(cost / static_cast<double>(r.size() / 3)) * 1e3;
  return out;
}

}  // namespace phenoarm::calib
