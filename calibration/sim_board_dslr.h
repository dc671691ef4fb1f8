// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>

#include "calibration/chessboard.h"
#include "calibration/sim_chessboard.h"
#include "core/result.h"
#include "core/types.h"
#include "devices/dslr/dslr.h"

/// The simulated DSLR of the calibration station: it sees a chessboard fixed in the base
/// frame. Here, not in devices/dslr/, because it renders with calibration's renderChessboard
/// and phenoarm_devices does not link phenoarm_calibration (it uses only the header-only Dslr
/// interface).
namespace phenoarm::calib {

/// The board of the simulated calibration station: 9 x 6 inner corners of 16 mm (with the
/// one-square margin 192 x 144 mm), so that at 0.5 m it fits the simulated EOS 6D's 360 x 240 mm
/// field of view at every roll the calibration plan uses (up to 20 degrees: 200 mm high).
ChessboardSpec simCalibrationBoard();

/// Where that board stands, T_base_board: its centre at (150, -300, -250) mm, i.e. 340 mm from
/// the J1 axis to the front right, 150 mm above the plant table (z = -0.40 m, on a block), 750 mm
/// from the simulated plant's axis (outside its keep-out cylinder). The face is tilted 10 degrees
/// from horizontal towards the arm. Chosen by scanning board places with the calibrate command's
/// checks (IK, joint limits, safety boxes, keep-out, joint paths) for 10 to 20 views at 0.5 m
/// tilted up to 25 degrees: every view is reachable here, while a flat board on the table
/// farther out loses a quarter of them to the reach limit and the keep-out.
core::Pose simCalibrationBoardPose();

/// The board's face normal in the base frame (the direction the camera looks from).
Eigen::Vector3d simCalibrationBoardNormal();

/// A mounting moved from `nominal` by a translation (flange frame, metres) and a rotation
/// about the flange's fixed axes, X then Y then Z (radians): R = Rz Ry Rx R_nominal.
core::Pose perturbedMounting(const core::Pose& nominal, const Eigen::Vector3d& offset_m,
                             const Eigen::Vector3d& rotation_rad);

/// Where the flange stands now, T_base_flange in metres (Arm::readPose of the arm that carries
/// the camera).
using FlangePoseSource = std::function<core::Result<core::Pose>()>;

/// How the simulated board DSLR is built.
struct SimBoardDslrOptions {
  ChessboardSpec board = simCalibrationBoard();
  core::Pose T_base_board = simCalibrationBoardPose();
  SimCamera camera = eos6dSimCamera();
  /// The true mounting; the calibration in force may differ from it (that is what calibration
  /// recovers).
  core::Pose T_flange_dslr = core::Pose::Identity();
  ChessboardRenderParams render;  ///< render.seed + capture number seeds each image's noise
};

/// A Dslr that renders the board from where the arm says the flange is at the moment of
/// capture, through the true mounting (as SimTofCamera does for the ToF). Fails with Device when
/// the pose source fails.
class SimBoardDslr final : public devices::Dslr {
 public:
  SimBoardDslr(SimBoardDslrOptions options, FlangePoseSource flange_pose)
      : opt_(std::move(options)), flange_pose_(std::move(flange_pose)) {}

  /// The board image as R = G = B grey, with the true intrinsics in the metadata.
  core::Result<devices::DslrImage> capture() override;
  std::string describe() const override { return "sim board"; }

 private:
  SimBoardDslrOptions opt_;
  FlangePoseSource flange_pose_;
  std::uint64_t sequence_ = 0;
};

}  // namespace phenoarm::calib
