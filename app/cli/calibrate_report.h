// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "calibration/dslr_hand_eye.h"
#include "calibration/tof_hand_eye.h"
#include "core/types.h"

namespace phenoarm::app {

/// Prints the DSLR calibration to stdout: intrinsics, each hand-eye method's leave-one-out and
/// spread residuals (mm, degrees) with the chosen one marked, the nominal and recovered
/// mountings and their difference, and the difference from the simulator's true mounting.
void printReport(const calib::DslrHandEyeResult& r, const core::Pose& nominal,
                 const core::Pose& truth);

/// Prints the ToF calibration to stdout: the board measurement (plane and corner-fit RMS),
/// each method's leave-one-out and spread residuals (mm, degrees) with the chosen one marked,
/// the dimension-method (thesis) and recovered mountings and their difference, and the
/// difference from the simulator's true mounting.
void printTofReport(const calib::TofHandEyeResult& r, const core::Pose& dimension,
                    const core::Pose& truth);

}  // namespace phenoarm::app
