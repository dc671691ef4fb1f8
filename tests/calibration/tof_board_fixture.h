// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "calibration/sim_board_dslr.h"
#include "calibration/tof_calibration_board.h"
#include "calibration/tof_hand_eye.h"
#include "calibration/view_plan.h"
#include "core/thesis_mountings.h"
#include "devices/acquisition/station_config.h"
#include "devices/sim/chessboard_mesh.h"
#include "devices/sim/scene.h"
#include "devices/sim/tof_camera_sim.h"

namespace phenoarm::calib::testing {

/// The simulated station's ToF calibration board seen by the simulated SR4000 (range noise
/// 4 mm at 1 m, growing as d^1.5: 1.6 mm at 0.55 m), whose true mounting is off the thesis's
/// dimension-method mounting by about 5 mm and 1.4 degrees, as a re-mounted bracket would be.
struct TofBoardScene {
  ChessboardSpec board = simTofCalibrationBoard();
  core::Pose T_base_board = simTofCalibrationBoardPose();
  core::Pose nominal = core::thesisFlangeTof();
  core::Pose truth = perturbedMounting(nominal, Eigen::Vector3d(0.003, -0.004, 0.002),
                                       Eigen::Vector3d(0.8, -0.6, 1.0) * M_PI / 180.0);
  std::shared_ptr<devices::sim::TofCameraSim> camera;

  TofBoardScene() {
    devices::sim::Mesh world = devices::sim::buildStationScene(devices::acquisitionSceneParams());
    devices::sim::ChessboardMeshParams mesh;
    mesh.inner_cols = board.inner_cols;
    mesh.inner_rows = board.inner_rows;
    mesh.square_m = board.square_m;
    mesh.margin_squares = board.margin_squares;
    world.append(devices::sim::buildChessboardMesh(mesh, T_base_board));
    camera = std::make_shared<devices::sim::TofCameraSim>(world, devices::sim::TofCameraParams{});
  }

  Eigen::Vector3d boardCentreBase() const {
    const cv::Point3d c = board.centre();
    return T_base_board * Eigen::Vector3d(c.x, c.y, c.z);
  }

  /// The calibrate command's plan: views 0.55 m from the board, tilted up to 20 and rolled up
  /// to 15 degrees, turned into flange poses with the nominal mounting.
  std::vector<core::Pose> armPoses(int count) const {
    ViewPlanParams plan;
    plan.count = count;
    plan.distance_m = kTofBoardDistanceM;
    plan.max_tilt_deg = 20.0;
    plan.max_roll_deg = 15.0;
    std::vector<core::Pose> arm;
    for (const core::Pose& T : planBoardViews(boardCentreBase(), simCalibrationBoardNormal(), plan))
      arm.push_back(T * nominal.inverse());
    return arm;
  }

  /// The simulator's amplitudes are noise-free; a real amplitude image is not. Each pixel's
  /// amplitude is scaled by 1 + N(0, amplitude_noise) (shot noise of a few per cent), so the
  /// corners are found in a noisy image.
  double amplitude_noise = 0.03;

  /// What the camera at its true mounting sees from flange pose `T_base_flange`.
  core::Cloud render(const core::Pose& T_base_flange, std::uint64_t seed) const {
    core::Cloud cloud = camera->render(T_base_flange * truth, seed).cloud;
    std::mt19937_64 rng(seed ^ 0xA5A5A5A5ull);
    std::normal_distribution<double> gauss(0.0, amplitude_noise);
    for (core::TofPoint& p : cloud.points)
      p.amplitude = static_cast<float>(p.amplitude * std::max(0.0, 1.0 + gauss(rng)));
    return cloud;
  }

  /// The board pose the camera truly sees from `T_base_flange`.
  core::Pose trueTofBoard(const core::Pose& T_base_flange) const {
    return (T_base_flange * truth).inverse() * T_base_board;
  }

  std::vector<TofBoardFrame> frames(const std::vector<core::Pose>& arm, std::uint64_t seed) const {
    std::vector<TofBoardFrame> out;
    for (std::size_t k = 0; k < arm.size(); ++k)
      out.push_back({"view_" + std::to_string(k), render(arm[k], seed + k), arm[k]});
    return out;
  }
};

inline double translationErrorMm(const core::Pose& a, const core::Pose& b) {
  return (a.translation() - b.translation()).norm() * 1e3;
}
inline double rotationErrorDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

}  // namespace phenoarm::calib::testing
