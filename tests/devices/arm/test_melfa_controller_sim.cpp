// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_controller_sim.h"

#include <gtest/gtest.h>

#include "core/units.h"
#include "devices/arm/melfa_codec.h"

namespace phenoarm::devices {
namespace {

using Clock = MelfaControllerSim::Clock;
using core::kRadPerDeg;
using std::chrono::milliseconds;

// Drives the simulator with a hand-made clock: no sleeping, no timing in the test.
struct SimDriver {
  explicit SimDriver(MelfaSimOptions o = {})
      : sim(o), now(Clock::time_point{} + std::chrono::hours(1)) {}
  std::string send(const std::string& cmd) { return sim.handle(cmd + "\r", now).reply; }
  void advance(double seconds) {
    now += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  MelfaStateAnswer state() {
    auto r = decodeMelfaReply(send("1;1;STATE"));
    EXPECT_TRUE(r.ok());
    auto s = parseStateAnswer(r->answer);
    EXPECT_TRUE(s.ok()) << r->answer;
    return s.ok() ? *s : MelfaStateAnswer{};
  }
  void ready() {
    ASSERT_EQ(send("1;1;CNTLON"), "QoK");
    ASSERT_EQ(send("1;1;SRVON"), "QoK");
    advance(1.0);  // > servo_on_time_s
  }
  MelfaControllerSim sim;
  Clock::time_point now;
};

TEST(MelfaControllerSim, OpenAnswersAsRv3sd) {
  SimDriver d;
  auto r = decodeMelfaReply(d.send("1;1;OPEN=TEST"));
  ASSERT_TRUE(r.ok());
  auto o = parseOpenAnswer(r->answer);
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->robot_type, "RV-3SD");
  EXPECT_EQ(o->task_max, 8);
}

TEST(MelfaControllerSim, OperationRightAndServoRefusals) {
  SimDriver d;
  // melfa-r-protocol.md §7: starred commands without CNTLON -> 6020; motion with servo off -> 2000.
  EXPECT_EQ(d.send("1;1;SRVON"), "QeR6020");
  EXPECT_EQ(d.send("1;9;EXECMOV P1"), "QeR6020");
  EXPECT_EQ(d.send("1;1;OVRD=50"), "QeR6020");
  EXPECT_EQ(d.send("1;1;CNTLON"), "QoK");
  EXPECT_EQ(d.send("1;9;EXECJ1=(0,0,90,0,90,0)"), "QoK");
  EXPECT_EQ(d.send("1;9;EXECMOV J1"), "QeR2000");
  EXPECT_EQ(d.send("1;1;SRVON"), "QoK");
  EXPECT_FALSE(d.state().servoOn()) << "servo power takes servo_on_time_s to come up";
  EXPECT_EQ(d.send("1;9;EXECMOV J1"), "QeR2000");
  d.advance(0.6);
  EXPECT_TRUE(d.state().servoOn());
  EXPECT_TRUE(d.state().operationEnabled());
  EXPECT_EQ(d.send("1;1;BOGUS"), "QeR8100");
}

TEST(MelfaControllerSim, OperationRightBelongsToOneConnection) {
  MelfaControllerSim sim;
  const auto t = Clock::now();
  EXPECT_EQ(sim.handle("1;1;CNTLON", t, 1).reply, "QoK");
  EXPECT_EQ(sim.handle("1;1;OVRD=20", t, 2).reply, "QeR6020") << "connection 2 never took it";
  EXPECT_EQ(sim.handle("1;1;STATE", t, 2).reply.substr(0, 3), "QoK") << "reads need no right";
  sim.connectionClosed(t, 2);
  EXPECT_EQ(sim.handle("1;1;OVRD=20", t, 1).reply, "QoK");
  sim.connectionClosed(t, 1);
  EXPECT_FALSE(sim.snapshot(t).control_on);
}

TEST(MelfaControllerSim, MoveTakesTheTimeTheJointSpeedsGive) {
  SimDriver d;
  d.ready();
  ASSERT_EQ(d.send("1;1;OVRD=10"), "QoK");
  // J1 +90 deg alone at 10 %: v = 25 deg/s, ramp 0.01 s (a = 2500 deg/s^2), so
  // T = 90/25 + 0.01 = 3.61 s. Other joints do not move.
  ASSERT_EQ(d.send("1;9;EXECJ2=(90,0,90,0,90,0)"), "QoK");
  ASSERT_EQ(d.send("1;9;EXECMOV J2"), "QoK");
  d.advance(1.8);
  EXPECT_TRUE(d.state().running());
  auto mid = parseJposfAnswer(decodeMelfaReply(d.send("1;1;JPOSF"))->answer);
  ASSERT_TRUE(mid.ok());
  // Halfway in time (1.805 s of 3.61) is halfway in angle by the profile's symmetry.
  EXPECT_NEAR(mid->joints_deg[0], 45.0 * 1.8 / 1.805, 0.5);
  // Cruising at 25 deg/s about J1 with the flange 145 mm from the J1 axis (start pose x):
  // tip speed = 0.436 rad/s * 145 mm = 63.3 mm/s, reported by both position answers.
  EXPECT_NEAR(mid->speed_mm_s, 25 * kRadPerDeg * 145.0, 0.5);
  EXPECT_EQ(d.send("1;9;EXECMOV J2"), "QeR5640") << "second motion during a move is busy";
  d.advance(1.8);  // 3.6 s < 3.61 s
  EXPECT_TRUE(d.state().running());
  d.advance(0.02);
  EXPECT_FALSE(d.state().running());
  auto end = parseJposfAnswer(decodeMelfaReply(d.send("1;1;JPOSF"))->answer);
  ASSERT_TRUE(end.ok());
  EXPECT_NEAR(end->joints_deg[0], 90.0, 0.01);
}

TEST(MelfaControllerSim, Exec2RepliesWhenTheMoveEnds) {
  SimDriver d;
  d.ready();
  ASSERT_EQ(d.send("1;1;OVRD=100"), "QoK");
  // J1 +90 deg at 100 %: 90/250 + 0.1 = 0.46 s.
  ASSERT_EQ(d.send("1;9;EXECJ2=(90,0,90,0,90,0)"), "QoK");
  const auto r = d.sim.handle("1;9;EXEC2=MOV J2\r", d.now);
  EXPECT_EQ(r.reply, "QoK");
  EXPECT_NEAR(std::chrono::duration<double>(r.send_at - d.now).count(), 0.46, 1e-6);
}

TEST(MelfaControllerSim, PositionMoveServesTheReachedPose) {
  SimDriver d;
  d.ready();
  // A pose known to be reachable: FK of an in-limit joint set, sent as a P literal.
  const JointVector q{0.3, 0.2, 1.2, 0.1, 0.8, -0.2};
  const MelfaCartesian target = fromPose(forwardKinematics(q), configurationOf(q).fl1(), 0);
  ASSERT_EQ(d.send("1;9;EXECP1=" + formatPositionLiteral(target)), "QoK");
  ASSERT_EQ(d.send("1;9;EXECMOV P1"), "QoK");
  d.advance(30);
  auto p = parsePposfAnswer(decodeMelfaReply(d.send("1;1;PPOSF"))->answer);
  ASSERT_TRUE(p.ok());
  // The literal carries two decimals, so the arm stands within 0.005 mm (+ PPOSF rounding).
  EXPECT_NEAR(p->position.x_mm, target.x_mm, 0.011);
  EXPECT_NEAR(p->position.y_mm, target.y_mm, 0.011);
  EXPECT_NEAR(p->position.z_mm, target.z_mm, 0.011);
  EXPECT_EQ(p->position.fl1, target.fl1);
  EXPECT_DOUBLE_EQ(p->speed_mm_s, 0.0);
  // The simulator's own pose is the rounded literal's pose exactly (IK then FK).
  const MelfaCartesian sent = *parsePositionLiteral(formatPositionLiteral(target));
  EXPECT_LT((d.sim.pose(d.now).translation() - toPose(sent).translation()).norm(), 1e-9);
}

TEST(MelfaControllerSim, LinearMoveIsStraight) {
  SimDriver d;
  d.ready();
  const core::Pose start = d.sim.pose(d.now);
  core::Pose goal = start;
  goal.translation() += Eigen::Vector3d(0.05, 0.05, -0.05);
  const MelfaCartesian target = fromPose(goal, configurationOf(d.sim.joints(d.now)).fl1(), 0);
  ASSERT_EQ(d.send("1;9;EXECP2=" + formatPositionLiteral(target)), "QoK");
  ASSERT_EQ(d.send("1;9;EXECMVS P2"), "QoK");
  d.advance(0.2);
  ASSERT_TRUE(d.sim.moving(d.now));
  // Mid-move the flange lies on the segment start-goal (within the 64-sample chords).
  const Eigen::Vector3d p = d.sim.pose(d.now).translation();
  const Eigen::Vector3d a = start.translation(), b = goal.translation();
  const double u = (p - a).dot(b - a) / (b - a).squaredNorm();
  EXPECT_GT(u, 0.0);
  EXPECT_LT(u, 1.0);
  EXPECT_LT((a + u * (b - a) - p).norm(), 1e-3);
  d.advance(30);
  EXPECT_LT((d.sim.pose(d.now).translation() - b).norm(), 1e-5);
}

TEST(MelfaControllerSim, OutOfLimitTargetLatchesAnAlarmUntilReset) {
  SimDriver d;
  d.ready();
  ASSERT_EQ(d.send("1;9;EXECJ3=(0,140,90,0,90,0)"), "QoK");  // J2 140 > 135 deg
  EXPECT_EQ(d.send("1;9;EXECMOV J3"), "Qer2602");
  EXPECT_EQ(d.send("1;1;ERROR"), "Qok2602;2");
  EXPECT_EQ(d.state().error_number, 2602);
  ASSERT_EQ(d.send("1;9;EXECJ4=(10,0,90,0,90,0)"), "Qok");  // lower case while latched
  EXPECT_EQ(d.send("1;9;EXECMOV J4"), "Qer5600");
  EXPECT_EQ(d.send("1;1;ERRORMES2602"), "QokDestination position is outside the operating range");
  EXPECT_EQ(d.send("1;1;RSTALRM"), "QoK");
  EXPECT_EQ(d.send("1;1;ERROR"), "QoK");
  EXPECT_EQ(d.send("1;9;EXECMOV J4"), "QoK");
}

TEST(MelfaControllerSim, UnreachableAndWrongFlags) {
  SimDriver d;
  d.ready();
  ASSERT_EQ(d.send("1;9;EXECP1=(2000,0,500,180,0,180)(7,0)"), "QoK");  // 2 m: beyond reach
  EXPECT_EQ(d.send("1;9;EXECMOV P1"), "Qer2801");
  EXPECT_EQ(d.send("1;1;RSTALRM"), "QoK");
  EXPECT_EQ(d.send("1;9;EXECMOV P9"), "QeR8110") << "undefined variable";
}

TEST(MelfaControllerSim, FaultStallGarbageDrop) {
  MelfaSimOptions o;
  o.faults.stall_at = 2;
  o.faults.garbage_reply_at = 3;
  o.faults.drop_after_commands = 4;
  o.faults.reply_delay = milliseconds(250);
  MelfaControllerSim sim(o);
  const auto t = Clock::now();
  auto r1 = sim.handle("1;1;STATE", t);
  EXPECT_EQ(r1.action, MelfaControllerSim::Action::Reply);
  EXPECT_EQ(r1.send_at - t, milliseconds(250));
  EXPECT_EQ(sim.handle("1;1;STATE", t).action, MelfaControllerSim::Action::Stall);
  EXPECT_FALSE(decodeMelfaReply(sim.handle("1;1;STATE", t).reply).ok()) << "garbage";
  auto r4 = sim.handle("1;1;STATE", t);
  EXPECT_TRUE(r4.close_after);
  EXPECT_FALSE(sim.handle("1;1;STATE", t).close_after) << "each fault fires once";
}

TEST(MelfaControllerSim, RandomFaultsComeAtTheConfiguredRateAndRepeatWithTheSeed) {
  MelfaSimOptions o;
  o.faults.random_fault_probability = 0.3;
  o.faults.random_seed = 7;
  auto run = [&] {
    MelfaControllerSim sim(o);
    const auto t = Clock::now();
    std::string trace;
    for (int i = 0; i < 400; ++i) {
      const auto r = sim.handle("1;1;STATE", t);
      trace += r.action == MelfaControllerSim::Action::Stall ? 'S'
               : r.close_after                               ? 'D'
                                                             : r.reply[0];
    }
    return std::make_pair(sim.snapshot(t).random_faults, trace);
  };
  const auto [faults, trace] = run();
  // 400 draws at p = 0.3: mean 120, sd sqrt(400 * 0.3 * 0.7) = 9.2; 80..160 is over 4 sd.
  EXPECT_GT(faults, 80);
  EXPECT_LT(faults, 160);
  EXPECT_EQ(run().second, trace) << "same seed, same faults";
}

TEST(MelfaControllerSim, AlarmOnNthMoveStopsHalfwayAndCutsTheServo) {
  MelfaSimOptions o;
  o.faults.alarm_on_move = 2;
  SimDriver d(o);
  d.ready();
  ASSERT_EQ(d.send("1;1;OVRD=100"), "QoK");
  ASSERT_EQ(d.send("1;9;EXECJ2=(90,0,90,0,90,0)"), "QoK");
  ASSERT_EQ(d.send("1;9;EXECJ3=(0,0,90,0,90,0)"), "QoK");
  ASSERT_EQ(d.send("1;9;EXECMOV J2"), "QoK");
  d.advance(1);
  EXPECT_EQ(d.state().error_number, 0);
  ASSERT_EQ(d.send("1;9;EXECMOV J3"), "QoK");  // the 2nd move: 0.46 s, cut at 0.23 s
  d.advance(1);
  const MelfaStateAnswer s = d.state();
  EXPECT_EQ(s.error_number, 61);
  EXPECT_FALSE(s.servoOn());
  EXPECT_FALSE(s.running());
  // Halfway in time of a symmetric profile is halfway in angle: J1 at 45 deg.
  EXPECT_NEAR(d.sim.joints(d.now)[0] / kRadPerDeg, 45.0, 1e-6);
  EXPECT_EQ(d.send("1;1;ERROR"), "Qok0061;1");
}

}  // namespace
}  // namespace phenoarm::devices
