// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "devices/acquisition/flange_target_check.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/rv3sd_kinematics.h"
#include "devices/sim/session_simulator.h"

/// Plans the viewpoints of an acquisition and checks that the arm can take them.
namespace phenoarm::devices {


/// One planned viewpoint.
struct PlannedView {
  int index = 0;             ///< acquisition order, 0-based
  double azimuth_deg = 0;    ///< around the plant, seen from the arm (negative: right)
  core::Pose T_base_tof;     ///< where the camera should be, looking at the plant
  core::Pose T_base_flange;  ///< the flange target: T_base_tof * T_flange_tof^-1
  ViewProblem problem = ViewProblem::None;
  bool on_path = false;  ///< the problem is on the joint path to the view, not at the view
  std::string reason;    ///< empty when reachable; else a sentence naming the view and why
  /// The joints and structure flags chosen (the solution nearest the previous view's
  /// joints, weighted by joint time); set when the view itself is reachable.
  std::optional<JointVector> joints;
  std::optional<ArmConfiguration> configuration;

  bool reachable() const { return problem == ViewProblem::None; }
};

/// The views of one acquisition.
struct ViewPlan {
  std::vector<PlannedView> views;
  bool allReachable() const;
  /// One line per unreachable view (empty when all are reachable).
  std::string problems() const;
};

/// `count` azimuths spread evenly over [-span/2, span/2] degrees, right to left; one view
/// looks straight on (0). The thesis: 3 views over 70 degrees, -35, 0, 35.
std::vector<double> spreadAzimuths(int count, double span_deg = 70.0);

/// Plans the views of `arc` around the station's plant (look-at point look_at_height_m above
/// the stem base) with sim::planViewArc, converts each to a flange target, and checks in this
/// order: keep-out, safety box (checkSafeTarget of station.safety), inverse kinematics with
/// joint limits (choosing the configuration nearest the previous joints, starting from
/// `start_joints`), and the joint-interpolated path (MOV) from the previous joints, sampled
/// every few degrees, against the keep-out and the boxes. An unreachable view keeps its place
/// in the plan with its problem; the path to the next view is then checked from the last
/// reachable joints. Pure: nothing is sent to the arm.
ViewPlan planViews(const StationConfig& station, const sim::ViewArc& arc,
                   const JointVector& start_joints);

/// planViews in the arc's order or, when that has problems and the reverse order has none,
/// in reverse (views are recorded in acquisition order): an arm left at the last view of one
/// acquisition starts the next from there instead of swinging back past the plant.
ViewPlan planViewsNearestFirst(const StationConfig& station, const sim::ViewArc& arc,
                               const JointVector& start_joints);

}  // namespace phenoarm::devices
