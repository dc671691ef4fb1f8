// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/gripper_probe_execution.h"

#include <string>
#include <thread>

namespace phenoarm::devices {

namespace {

using core::ErrorCode;

/// Sets the gripper and checks the controller reports it so.
core::Status setAndCheckGripper(Arm& arm, bool open) {
  if (auto s = arm.setGripper(open); !s) return s;
  auto now = arm.gripperOpen();
  if (!now) return now.error();
  if (*now != open)
    return core::makeError(ErrorCode::Device,
                           std::string("the gripper was told to ") + (open ? "open" : "close") +
                               " but reports " + (*now ? "open" : "closed") +
                               "; check its air supply and the hand output wiring.");
  return core::Ok{};
}

core::Error atStep(int leaf, const char* step, const core::Error& e) {
  return core::makeError(e.code,
                         "Probe of leaf " + std::to_string(leaf) + ", " + step + ": " + e.message);
}

core::Error cancelledAt(int leaf, const char* step) {
  return core::makeError(ErrorCode::Cancelled, "Probe of leaf " + std::to_string(leaf) +
                                                   " cancelled before " + step +
                                                   "; the arm stands where it stopped.");
}

MoveOptions moveOptions(bool linear, const std::optional<JointVector>& planned) {
  MoveOptions m;
  m.linear = linear;
  if (planned) m.configuration = configurationOf(*planned);
  return m;
}

}  // namespace

core::Result<ProbeExecution> executeGripperProbe(Arm& arm, const GripperProbePlan& plan,
                                                 core::Progress& progress,
                                                 const ProbeRunOptions& options) {
  const int leaf = plan.leaf_index;
  if (!plan.reachable())
    return core::makeError(ErrorCode::InvalidInput, plan.reason + "; nothing was moved.");

  // Steps before the gripper holds the leaf: a failure leaves nothing to undo.
  struct Step {
    const char* name;
    const core::Pose* target;
    bool linear;
    const std::optional<JointVector>* joints;
  };
  if (progress.cancelled()) return cancelledAt(leaf, "opening the gripper");
  progress.report(0.0, "opening the gripper");
  if (auto s = setAndCheckGripper(arm, true); !s)
    return atStep(leaf, "opening the gripper", s.error());
  for (const Step& st :
       {Step{"the approach", &plan.T_base_flange_approach, false, &plan.approach_joints},
        Step{"the touch", &plan.T_base_flange_touch, true, &plan.touch_joints}}) {
    if (progress.cancelled()) return cancelledAt(leaf, st.name);
    progress.report(st.linear ? 0.3 : 0.1, std::string("moving to ") + st.name);
    if (auto s = arm.moveTo(*st.target, moveOptions(st.linear, *st.joints)); !s)
      return atStep(leaf, st.name, s.error());
  }
  ProbeExecution run;
  auto reached = arm.readPose();
  if (!reached) return atStep(leaf, "reading the reached pose", reached.error());
  run.T_base_flange_reached = *reached;
  run.T_base_gripper_reached = *reached * options.T_flange_gripper;
  if (progress.cancelled()) return cancelledAt(leaf, "closing the gripper");
  progress.report(0.5, "closing the gripper");
  if (auto s = setAndCheckGripper(arm, false); !s) {
    // It may hold the leaf half-closed: let go before reporting.
    const bool released = arm.setGripper(true).ok();
    return atStep(leaf,
                  released ? "closing the gripper (opened again)"
                           : "closing the gripper (it may still hold the leaf)",
                  s.error());
  }
  if (options.hold.count() > 0) std::this_thread::sleep_for(options.hold);
  // Opening comes before honouring a cancel: a stopped arm must not keep a leaf clamped.
  progress.report(0.7, "opening the gripper");
  if (auto s = setAndCheckGripper(arm, true); !s)
    return atStep(leaf,
                  "opening the gripper at the leaf (it may still hold the leaf; open it by hand)",
                  s.error());
  if (progress.cancelled()) {
    core::Error e = cancelledAt(leaf, "the retreat");
    e.message += " The gripper was opened and let go of the leaf.";
    return e;
  }
  progress.report(0.8, "retreating");
  if (auto s = arm.moveTo(plan.T_base_flange_retreat, moveOptions(true, plan.retreat_joints)); !s)
    return atStep(leaf, "the retreat (the gripper is open)", s.error());
  progress.report(1.0, "done");
  return run;
}

}  // namespace phenoarm::devices
