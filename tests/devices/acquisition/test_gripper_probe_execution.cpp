// SPDX-License-Identifier: GPL-3.0-or-later
// A leaf probe against melfa-sim on loopback (in-process, ephemeral port), through an Arm
// that records every call and the hand state the controller reports (HNDSTS) after it.
#include "devices/acquisition/gripper_probe_execution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/units.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "tests/devices/acquisition/probe_fixtures.h"

namespace phenoarm::devices {
namespace {

using core::ErrorCode;
using std::chrono::milliseconds;
using testing_probe::levelLeaf;
using testing_probe::powerUpJoints;
using testing_probe::probingStation;

/// Forwards to a real Arm and logs each move and gripper command; after a gripper command it
/// logs what the controller then reports ("-> open" / "-> closed").
class RecordingArm final : public Arm {
 public:
  explicit RecordingArm(Arm& inner) : inner_(inner) {}
  std::vector<std::string> log;
  std::function<void(const std::string&)> after;  ///< called with each log entry

  core::Status connect() override { return inner_.connect(); }
  core::Status moveTo(const core::Pose& T, const MoveOptions& o) override {
    auto s = inner_.moveTo(T, o);
    add(std::string(o.linear ? "MVS" : "MOV") + (s ? "" : " failed"));
    return s;
  }
  core::Result<core::Pose> readPose() override { return inner_.readPose(); }
  core::Result<JointVector> readJoints() override { return inner_.readJoints(); }
  core::Status setGripper(bool open) override {
    auto s = inner_.setGripper(open);
    auto now = inner_.gripperOpen();
    add(std::string(open ? "HNDON" : "HNDOFF") + " -> " + (!now ? "?" : *now ? "open" : "closed"));
    return s;
  }
  core::Result<bool> gripperOpen() override { return inner_.gripperOpen(); }
  core::Status stop() override { return inner_.stop(); }
  core::Status resetAlarm() override { return inner_.resetAlarm(); }
  core::Result<ArmStatus> status() override { return inner_.status(); }
  void requestStop() override { inner_.requestStop(); }
  void clearStop() override { inner_.clearStop(); }
  core::Status shutdown() override { return inner_.shutdown(); }

 private:
  void add(const std::string& entry) {
    log.push_back(entry);
    if (after) after(entry);
  }
  Arm& inner_;
};

/// melfa-sim, a client with the probe's safety config, and the plan for a level leaf.
struct ProbeStation {
  ProbeStation() {
    MelfaSimServerOptions so;
    so.port = 0;
    so.sim.time_scale = 20;
    so.sim.servo_on_time_s = 0;
    server = std::make_unique<MelfaSimServer>(so);
    EXPECT_TRUE(server->start().ok());
    MelfaClientOptions co;
    co.port = server->port();
    co.connect_timeout = milliseconds(1000);
    co.command_timeout = milliseconds(800);
    co.move_timeout = milliseconds(30000);
    // The driver checks every target too, so it must know the gripper and the probe keep-out.
    co.safety = probeSafetyConfig(station, options);
    client = std::make_unique<MelfaClient>(co);
    arm = std::make_unique<RecordingArm>(*client);
    auto c = arm->connect();
    EXPECT_TRUE(c.ok()) << c.error().message;
    plan = planGripperProbe(station, leaf, 3, powerUpJoints(), options);
    EXPECT_TRUE(plan.reachable()) << plan.reason;
  }

  StationConfig station = probingStation();
  GripperProbeOptions options;
  LeafTargetFrame leaf = levelLeaf(Eigen::Vector3d(0.40, 0.10, -0.10));
  std::unique_ptr<MelfaSimServer> server;
  std::unique_ptr<MelfaClient> client;
  std::unique_ptr<RecordingArm> arm;
  GripperProbePlan plan;
};

/// The largest TCP error the controller's number format allows: the target literal and the
/// PPOSF read-back each round x, y, z to 0.01 mm (at most 0.005 mm each, sqrt(3) * 0.005 mm
/// together) and A, B, C to 0.01 deg (at most sqrt(3) * 0.005 deg of rotation), which the
/// 150 mm mounting turns into 0.150 m * that angle at the TCP. Twice (sent, read back).
double resolutionBoundM() {
  const double pos = std::sqrt(3.0) * 0.005e-3;
  const double rot = std::sqrt(3.0) * 0.005 * core::kRadPerDeg * 0.150;
  return 2 * (pos + rot);
}

TEST(GripperProbeExecution, OpensApproachesTouchesClosesOpensAndRetreats) {
  ProbeStation s;
  core::NullProgress progress;
  auto run = executeGripperProbe(*s.arm, s.plan, progress);
  ASSERT_TRUE(run) << run.error().message;
  // The order the issue asks for, with the controller's hand state after each command.
  const std::vector<std::string> expected{"HNDON -> open",    "MOV",           "MVS",
                                          "HNDOFF -> closed", "HNDON -> open", "MVS"};
  EXPECT_EQ(s.arm->log, expected);
  // The TCP the arm reached (read back from the controller) is the leaf centre, within the
  // number format's resolution; the simulated arm is otherwise exact.
  const double err = (run->T_base_gripper_reached.translation() - s.leaf.center()).norm();
  EXPECT_LT(err, resolutionBoundM()) << err * 1e3 << " mm";
  EXPECT_TRUE(run->T_base_gripper_reached.isApprox(
      run->T_base_flange_reached * s.options.T_flange_gripper, 1e-12));
  // And the arm ends at the retreat pose, with the gripper open.
  EXPECT_LT((s.server->pose().translation() - s.plan.T_base_flange_retreat.translation()).norm(),
            resolutionBoundM());
  auto open = s.client->gripperOpen();
  ASSERT_TRUE(open);
  EXPECT_TRUE(*open);
}

TEST(GripperProbeExecution, UnreachablePlanMovesNothing) {
  ProbeStation s;
  const GripperProbePlan far =
      planGripperProbe(s.station, levelLeaf(Eigen::Vector3d(2.0, 0, 0.1)), 6, powerUpJoints());
  const core::Pose before = s.server->pose();
  core::NullProgress progress;
  auto run = executeGripperProbe(*s.arm, far, progress);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(run.error().message.find("Leaf 6 cannot be probed"), std::string::npos)
      << run.error().message;
  EXPECT_NE(run.error().message.find("nothing was moved"), std::string::npos);
  EXPECT_TRUE(s.arm->log.empty());
  EXPECT_TRUE(s.server->pose().isApprox(before, 1e-12));
}

TEST(GripperProbeExecution, StopRequestedBeforeTheApproachCancelsWithoutMoving) {
  ProbeStation s;
  const core::Pose before = s.server->pose();
  s.arm->requestStop();  // latched: the next move stops the arm instead
  core::NullProgress progress;
  auto run = executeGripperProbe(*s.arm, s.plan, progress);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ErrorCode::Cancelled) << run.error().message;
  EXPECT_NE(run.error().message.find("the approach"), std::string::npos) << run.error().message;
  EXPECT_EQ(s.arm->log, (std::vector<std::string>{"HNDON -> open", "MOV failed"}));
  EXPECT_LT((s.server->pose().translation() - before.translation()).norm(), 1e-9);
}

TEST(GripperProbeExecution, CancelWhileHoldingTheLeafLetsGoAndDoesNotRetreat) {
  ProbeStation s;
  core::CancelFlag cancel;
  s.arm->after = [&](const std::string& e) {
    if (e.rfind("HNDOFF", 0) == 0) cancel.cancel();  // the user cancels once the leaf is held
  };
  auto run = executeGripperProbe(*s.arm, s.plan, cancel);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ErrorCode::Cancelled);
  EXPECT_NE(run.error().message.find("opened and let go"), std::string::npos)
      << run.error().message;
  const std::vector<std::string> expected{"HNDON -> open", "MOV", "MVS", "HNDOFF -> closed",
                                          "HNDON -> open"};
  EXPECT_EQ(s.arm->log, expected);
  // Still at the touch pose: no retreat after the cancel.
  EXPECT_LT((s.server->pose().translation() - s.plan.T_base_flange_touch.translation()).norm(),
            resolutionBoundM());
}

}  // namespace
}  // namespace phenoarm::devices
