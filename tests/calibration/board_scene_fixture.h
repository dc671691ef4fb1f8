// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "calibration/calibration_store.h"
#include "calibration/dslr_hand_eye.h"
#include "calibration/sim_chessboard.h"
#include "calibration/view_plan.h"

namespace phenoarm::calib::testing {

/// A chessboard lying face up on the table in front of the arm, and a DSLR whose true mounting
/// differs from the drawing's (nominal) by a few mm and degrees, as a re-mounted bracket would.
struct BoardScene {
  ChessboardSpec board;
  SimCamera camera = eos6dSimCamera();
  core::Pose T_base_board = core::Pose::Identity();
  core::Pose T_flange_dslr_nominal = dimensionMethodDefaults().dslr.T_flange_sensor;
  core::Pose T_flange_dslr_true = core::Pose::Identity();

  BoardScene() {
    // Face up: the board's z (into the face, see ChessboardSpec) points down.
    T_base_board.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    T_base_board.translation() = Eigen::Vector3d(0.55, -0.10, 0.02);
    core::Pose delta = core::Pose::Identity();
    delta.linear() =
        Eigen::AngleAxisd(1.5 * M_PI / 180.0, Eigen::Vector3d(0.3, -0.5, 0.8).normalized())
            .toRotationMatrix();
    delta.translation() = Eigen::Vector3d(0.0021, -0.0032, 0.0015);
    T_flange_dslr_true = T_flange_dslr_nominal * delta;
  }

  /// Arm poses planned with the nominal mounting, so the true camera sees the board slightly off.
  std::vector<core::Pose> armPoses(int count) const {
    ViewPlanParams plan;
    plan.count = count;
    plan.distance_m = 0.65;  // board, margin and roll stay inside the 0.47 x 0.31 m field of view
    plan.max_roll_deg = 20.0;
    const cv::Point3d c = board.centre();
    std::vector<core::Pose> arm;
    for (const core::Pose& T_base_dslr : planBoardViews(
             T_base_board * Eigen::Vector3d(c.x, c.y, c.z), Eigen::Vector3d::UnitZ(), plan)) {
      arm.push_back(T_base_dslr * T_flange_dslr_nominal.inverse());
    }
    return arm;
  }

  core::Pose T_dslr_board(const core::Pose& T_base_flange) const {
    return (T_base_flange * T_flange_dslr_true).inverse() * T_base_board;
  }

  std::vector<BoardImage> images(int count, const ChessboardRenderParams& render = {}) const {
    std::vector<BoardImage> out;
    int k = 0;
    for (const core::Pose& T : armPoses(count)) {
      ChessboardRenderParams r = render;
      r.seed = render.seed + static_cast<std::uint64_t>(k);
      out.push_back(
          {"view_" + std::to_string(k++), renderChessboard(board, T_dslr_board(T), camera, r), T});
    }
    return out;
  }
};

}  // namespace phenoarm::calib::testing
