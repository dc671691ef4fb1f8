// SPDX-License-Identifier: GPL-3.0-or-later
// The TCP client against the simulator on loopback (ephemeral port), one test per fault kind.
#include "devices/arm/melfa_client.h"

#include <gtest/gtest.h>

#include <boost/asio.hpp>

#include <thread>

#include "core/units.h"
#include "devices/arm/melfa_sim_server.h"

namespace phenoarm::devices {
namespace {

using core::ErrorCode;
using core::kRadPerDeg;
using std::chrono::milliseconds;

// The connect sequence is OPEN(1) CNTLON(2) STATE(3) OVRD(4) SRVON(5) STATE(6) with the servo
// coming on at once (servo_on_time_s = 0); a default moveTo then sends JPOSF(7), the position
// assignment (8) and MOV (9) before polling. Fault positions below use these numbers.
constexpr int kConnectCommands = 6;
constexpr int kJposfOfFirstMove = 7;
constexpr int kAssignOfFirstMove = 8;
constexpr int kMovOfFirstMove = 9;

MelfaSimServerOptions simOptions(MelfaSimFaults faults = {}, double time_scale = 20) {
  MelfaSimServerOptions o;
  o.port = 0;
  o.sim.time_scale = time_scale;
  o.sim.servo_on_time_s = 0;
  o.sim.faults = faults;
  return o;
}

MelfaClientOptions clientOptions(std::uint16_t port) {
  MelfaClientOptions o;
  o.port = port;
  o.connect_timeout = milliseconds(1000);
  o.command_timeout = milliseconds(800);  // short, so a stall fails fast; ample on loopback
  o.servo_on_timeout = milliseconds(2000);
  o.move_timeout = milliseconds(20000);
  return o;
}

// Reachable targets (FK of in-limit joints) that the default safety volume accepts.
core::Pose targetA() {
  return forwardKinematics(
      {20 * kRadPerDeg, 10 * kRadPerDeg, 80 * kRadPerDeg, 0, 70 * kRadPerDeg, 0});
}
core::Pose targetB() {
  return forwardKinematics(
      {-25 * kRadPerDeg, 0, 95 * kRadPerDeg, 10 * kRadPerDeg, 60 * kRadPerDeg, 0});
}

struct Loopback {
  explicit Loopback(MelfaSimFaults f = {}, double time_scale = 20)
      : server(simOptions(f, time_scale)) {
    auto s = server.start();
    EXPECT_TRUE(s.ok()) << s.error().message;
  }
  MelfaSimServer server;
};

void expectAt(const MelfaSimServer& server, const core::Pose& T) {
  // Literal rounding (0.005 mm) is all that separates the reached from the commanded pose.
  EXPECT_LT((server.pose().translation() - T.translation()).norm() * 1e3, 0.01);
}

TEST(MelfaClient, TargetsAreSafeAndReachable) {
  // Fixture check, so a failure below is about the client and not about the poses.
  EXPECT_TRUE(checkSafeTarget(defaultSafetyConfig(), targetA()).ok());
  EXPECT_TRUE(checkSafeTarget(defaultSafetyConfig(), targetB()).ok());
}

TEST(MelfaClient, ConnectsMovesAndReadsTheReachedPose) {
  Loopback sim;
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  EXPECT_EQ(arm.robotType(), "RV-3SD");
  EXPECT_EQ(sim.server.snapshot().commands, kConnectCommands);
  auto st = arm.status();
  ASSERT_TRUE(st.ok());
  EXPECT_TRUE(st->servo_on);
  EXPECT_EQ(st->override_percent, 10);
  for (const core::Pose& T : {targetA(), targetB()}) {
    auto m = arm.moveTo(T);
    ASSERT_TRUE(m.ok()) << m.error().message;
    expectAt(sim.server, T);
    auto p = arm.readPose();
    ASSERT_TRUE(p.ok());
    // PPOSF has two decimals: within 0.01 mm of where the simulator stands.
    EXPECT_LT((p->translation() - sim.server.pose().translation()).norm() * 1e3, 0.01);
  }
  auto lin = arm.moveTo(targetA(), MoveOptions{true, std::nullopt});
  ASSERT_TRUE(lin.ok()) << lin.error().message;
  expectAt(sim.server, targetA());
}

TEST(MelfaClient, Exec2CompletionFormMoves) {
  Loopback sim;
  MelfaClientOptions o = clientOptions(sim.server.port());
  o.exec2_completion = true;
  MelfaClient arm(o);
  auto m = arm.moveTo(targetB());
  ASSERT_TRUE(m.ok()) << m.error().message;
  expectAt(sim.server, targetB());
}

TEST(MelfaClient, Exec2CompletionReportsAnAlarm) {
  MelfaSimFaults f;
  f.alarm_on_move = 1;
  Loopback sim(f);
  MelfaClientOptions o = clientOptions(sim.server.port());
  o.exec2_completion = true;
  MelfaClient arm(o);
  auto m = arm.moveTo(targetB());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Device);
  EXPECT_NE(m.error().message.find("0061"), std::string::npos) << m.error().message;
}

TEST(MelfaClient, GripperOpensAndCloses) {
  Loopback sim;
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.setGripper(true).ok());
  EXPECT_TRUE(*arm.gripperOpen());
  ASSERT_TRUE(arm.setGripper(false).ok());
  EXPECT_FALSE(*arm.gripperOpen());
}

TEST(MelfaClient, UnsafeTargetIsRefusedBeforeAnythingIsSent) {
  Loopback sim;
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  core::Pose T = targetA();
  T.translation().z() = 1.0;  // above the 859 mm top of the working volume
  auto m = arm.moveTo(T);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(m.error().message.find("refused"), std::string::npos) << m.error().message;
  EXPECT_EQ(sim.server.snapshot().commands, kConnectCommands);
}

TEST(MelfaClient, UnreachableTargetIsRefusedLocally) {
  Loopback sim;
  MelfaClientOptions o = clientOptions(sim.server.port());
  o.safety.flange_box.min_m = Eigen::Vector3d(-5, -5, -5);  // let the safety check pass
  o.safety.flange_box.max_m = Eigen::Vector3d(5, 5, 5);
  o.safety.camera_box = o.safety.flange_box;
  o.safety.plant.radius_m = 0;
  MelfaClient arm(o);
  ASSERT_TRUE(arm.connect().ok());
  core::Pose T = targetA();
  T.translation() = Eigen::Vector3d(2.0, 0, 0.4);  // 2 m: beyond the ~0.73 m reach
  auto m = arm.moveTo(T);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("reach"), std::string::npos) << m.error().message;
  EXPECT_EQ(sim.server.snapshot().alarm, 0) << "nothing was sent, so no alarm";
}

TEST(MelfaClient, OverrideAboveTheSafetyLimitIsRefused) {
  Loopback sim;
  MelfaClientOptions o = clientOptions(sim.server.port());
  o.override_percent = 50;  // default limit 30 %
  MelfaClient arm(o);
  auto c = arm.connect();
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::InvalidInput);
  EXPECT_EQ(sim.server.snapshot().commands, 0);
}

TEST(MelfaClient, ControllerRefusalGivesNumberAndTextThenResets) {
  Loopback sim;
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  // targetA is reachable only with the Right flag; forcing Left makes the controller refuse
  // (FL1 disagrees, 2810, or Left out of reach, 2801), latching an alarm.
  ArmConfiguration left;
  left.right = false;
  auto m = arm.moveTo(targetA(), MoveOptions{false, left});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Device);
  EXPECT_TRUE(m.error().message.find("2810") != std::string::npos ||
              m.error().message.find("2801") != std::string::npos ||
              m.error().message.find("2602") != std::string::npos)
      << m.error().message;
  EXPECT_NE(m.error().message.find("alarm is latched"), std::string::npos) << m.error().message;
  EXPECT_NE(arm.status()->alarm_number, 0);
  ASSERT_TRUE(arm.resetAlarm().ok());
  EXPECT_EQ(arm.status()->alarm_number, 0);
  auto again = arm.moveTo(targetA());
  ASSERT_TRUE(again.ok()) << again.error().message;
}

TEST(MelfaClient, ReplyDelayBeyondTheTimeoutIsATimeout) {
  MelfaSimFaults f;
  f.reply_delay = milliseconds(3000);  // > 800 ms command timeout
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto c = arm.connect();
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::Timeout);
  EXPECT_NE(c.error().message.find("OPEN="), std::string::npos) << c.error().message;
}

TEST(MelfaClient, ReplyDelayWithinTheTimeoutWorks) {
  MelfaSimFaults f;
  f.reply_delay = milliseconds(30);
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_TRUE(m.ok()) << m.error().message;
  expectAt(sim.server, targetA());
}

TEST(MelfaClient, DroppedConnectionDuringAQueryIsReconnectedAndRetried) {
  MelfaSimFaults f;
  f.drop_after_commands = kConnectCommands;  // the first move's JPOSF meets a closed socket
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  auto m = arm.moveTo(targetA());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(arm.connectionCount(), 2);
  expectAt(sim.server, targetA());
}

TEST(MelfaClient, DroppedConnectionBeforeAMotionCommandIsAnErrorThenRecovers) {
  MelfaSimFaults f;
  f.drop_after_commands = kAssignOfFirstMove;  // MOV is sent into a closed connection
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Io);
  EXPECT_NE(m.error().message.find("EXECMOV"), std::string::npos) << m.error().message;
  EXPECT_FALSE(sim.server.snapshot().moving) << "the MOV never reached the controller";
  auto again = arm.moveTo(targetA());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(arm.connectionCount(), 2);
  expectAt(sim.server, targetA());
}

/// What a caller must see for a garbage reply: its own code and a message saying what to check.
void expectGarbageReplyError(const core::Error& e, const std::string& command, std::uint16_t port) {
  EXPECT_EQ(e.code, ErrorCode::Protocol) << e.message;
  EXPECT_NE(e.message.find("\"" + command), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("unusable"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("protocol settings"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("port " + std::to_string(port) + " is its R-protocol port"),
            std::string::npos)
      << e.message;
}

TEST(MelfaClient, GarbageReplyToAMotionCommandIsAProtocolErrorThenRecovers) {
  MelfaSimFaults f;
  f.garbage_reply_at = kMovOfFirstMove;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_FALSE(m.ok());
  expectGarbageReplyError(m.error(), "EXECMOV", sim.server.port());
  EXPECT_FALSE(sim.server.snapshot().moving) << "the garbled MOV was not executed";
  auto again = arm.moveTo(targetA());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(arm.connectionCount(), 2) << "the garbage closed the connection";
  expectAt(sim.server, targetA());
}

TEST(MelfaClient, GarbageReplyAtConnectIsAProtocolError) {
  // A service that is not the R-protocol answers the very first command (OPEN) with garbage.
  MelfaSimFaults f;
  f.garbage_reply_at = 1;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto c = arm.connect();
  ASSERT_FALSE(c.ok());
  expectGarbageReplyError(c.error(), "OPEN=", sim.server.port());
  EXPECT_TRUE(arm.connect().ok()) << "a one-off garbage reply leaves the next connect working";
}

TEST(MelfaClient, GarbageReplyToAQueryIsRetried) {
  MelfaSimFaults f;
  f.garbage_reply_at = kJposfOfFirstMove;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(arm.connectionCount(), 2);
}

TEST(MelfaClient, StallOnAMotionCommandTimesOutThenRecovers) {
  MelfaSimFaults f;
  f.stall_at = kMovOfFirstMove;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Timeout);
  EXPECT_NE(m.error().message.find("EXECMOV"), std::string::npos) << m.error().message;
  auto again = arm.moveTo(targetA());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(arm.connectionCount(), 2);
}

TEST(MelfaClient, StallOnAQueryIsRetriedAfterReconnecting) {
  MelfaSimFaults f;
  f.stall_at = kJposfOfFirstMove;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(arm.connectionCount(), 2);
}

TEST(MelfaClient, AlarmDuringAMoveIsReportedAndCanBeReset) {
  MelfaSimFaults f;
  f.alarm_on_move = 1;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  auto m = arm.moveTo(targetA());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Device);
  EXPECT_NE(m.error().message.find("0061"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find("Emergency stop"), std::string::npos) << m.error().message;
  auto st = arm.status();
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->alarm_number, 61);
  EXPECT_FALSE(st->servo_on) << "a level-1 alarm cuts the servo";
  ASSERT_TRUE(arm.resetAlarm().ok());
  EXPECT_TRUE(arm.status()->servo_on);
  auto again = arm.moveTo(targetA());
  ASSERT_TRUE(again.ok()) << again.error().message;
  expectAt(sim.server, targetA());
}

TEST(MelfaClient, RequestStopFromAnotherThreadCancelsTheMove) {
  Loopback sim({}, 1.0);  // real time: the J1 swing below takes seconds at 10 %
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  const core::Pose far = forwardKinematics(
      {-60 * kRadPerDeg, 10 * kRadPerDeg, 80 * kRadPerDeg, 0, 70 * kRadPerDeg, 0});
  ASSERT_TRUE(checkSafeTarget(defaultSafetyConfig(), far).ok());
  std::thread stopper([&] {
    // Bounded wait, so a move that never starts fails the test instead of hanging it.
    for (int i = 0; i < 500 && !sim.server.snapshot().moving; ++i)
      std::this_thread::sleep_for(milliseconds(10));
    arm.requestStop();
  });
  auto m = arm.moveTo(far);
  stopper.join();
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Cancelled);
  const auto snap = sim.server.snapshot();
  EXPECT_FALSE(snap.moving);
  EXPECT_FALSE(snap.servo_on);
  EXPECT_GT((sim.server.pose().translation() - far.translation()).norm(), 0.01)
      << "stopped short of the target";
}

TEST(MelfaClient, StopRequestedBetweenMovesCancelsTheNextMoveUntilCleared) {
  Loopback sim;
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.moveTo(targetA()).ok());
  arm.requestStop();  // no move runs: e.g. the Stop button during a capture
  const int commands_before = sim.server.snapshot().commands;
  auto m = arm.moveTo(targetB());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Cancelled) << m.error().message;
  EXPECT_NE(m.error().message.find("clearStop"), std::string::npos) << m.error().message;
  // Only STOP and SRVOFF went out (as a stop during a move sends): no target, no MOV.
  EXPECT_EQ(sim.server.snapshot().commands, commands_before + 2);
  EXPECT_FALSE(sim.server.snapshot().servo_on);
  expectAt(sim.server, targetA());  // it did not move towards B
  // The stop latches: a second move is refused too, as nothing cleared it.
  auto second = arm.moveTo(targetB());
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, ErrorCode::Cancelled);
  expectAt(sim.server, targetA());

  arm.clearStop();
  ASSERT_TRUE(arm.resetAlarm().ok());  // the stop turned the servo off; bring it back
  auto again = arm.moveTo(targetB());
  ASSERT_TRUE(again.ok()) << again.error().message;
  expectAt(sim.server, targetB());
}

TEST(MelfaClient, StopRequestedBeforeConnectingSendsNothing) {
  Loopback sim;
  MelfaClient arm(clientOptions(sim.server.port()));
  arm.requestStop();
  auto m = arm.moveTo(targetA());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Cancelled);
  EXPECT_NE(m.error().message.find("not connected"), std::string::npos) << m.error().message;
  EXPECT_EQ(sim.server.snapshot().commands, 0);
  arm.clearStop();
  auto again = arm.moveTo(targetA());
  ASSERT_TRUE(again.ok()) << again.error().message;
  expectAt(sim.server, targetA());
}

TEST(MelfaClient, StopDuringAMoveAlsoLatches) {
  // A stop during a move cancels it, and the next move too, until cleared (the same contract
  // as a stop between moves).
  Loopback sim({}, 1.0);  // real time: the J1 swing takes seconds at 10 %
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  const core::Pose far = forwardKinematics(
      {-60 * kRadPerDeg, 10 * kRadPerDeg, 80 * kRadPerDeg, 0, 70 * kRadPerDeg, 0});
  std::thread stopper([&] {
    for (int i = 0; i < 500 && !sim.server.snapshot().moving; ++i)
      std::this_thread::sleep_for(milliseconds(10));
    arm.requestStop();
  });
  auto m = arm.moveTo(far);
  stopper.join();
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Cancelled);
  const core::Pose stopped_at = sim.server.pose();
  auto next = arm.moveTo(targetA());
  ASSERT_FALSE(next.ok());
  EXPECT_EQ(next.error().code, ErrorCode::Cancelled);
  EXPECT_LT((sim.server.pose().translation() - stopped_at.translation()).norm() * 1e3, 0.01)
      << "the refused move did not move the arm";
}

// Sends one raw request on a separate connection, as a second client (or pendant) would.
std::string sendRaw(std::uint16_t port, const std::string& request) {
  namespace asio = boost::asio;
  asio::io_context io;
  asio::ip::tcp::socket s(io);
  s.connect({asio::ip::make_address("127.0.0.1"), port});
  asio::write(s, asio::buffer(request + "\r"));
  asio::streambuf buf;
  const std::size_t n = asio::read_until(s, buf, '\r');
  return std::string(asio::buffers_begin(buf.data()),
                     asio::buffers_begin(buf.data()) + static_cast<std::ptrdiff_t>(n) - 1);
}

TEST(MelfaClient, MoveStoppedElsewhereWithoutAlarmIsReportedNotAwaited) {
  Loopback sim({}, 1.0);
  MelfaClient arm(clientOptions(sim.server.port()));
  ASSERT_TRUE(arm.connect().ok());
  const core::Pose far = forwardKinematics(
      {-60 * kRadPerDeg, 10 * kRadPerDeg, 80 * kRadPerDeg, 0, 70 * kRadPerDeg, 0});
  std::string stop_reply;
  std::thread other([&] {
    for (int i = 0; i < 500 && !sim.server.snapshot().moving; ++i)
      std::this_thread::sleep_for(milliseconds(10));
    stop_reply = sendRaw(sim.server.port(), "1;1;STOP");
  });
  auto m = arm.moveTo(far);  // would otherwise wait for the 20 s move timeout
  other.join();
  EXPECT_EQ(stop_reply, "QoK");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Device);
  EXPECT_NE(m.error().message.find("stopped without an alarm"), std::string::npos)
      << m.error().message;
  // The other connection closing did not take this client's operation right away.
  auto again = arm.moveTo(targetA());
  EXPECT_TRUE(again.ok()) << again.error().message;
}

TEST(MelfaClient, DestructionTurnsTheServoOffAndReleasesControl) {
  Loopback sim;
  {
    MelfaClient arm(clientOptions(sim.server.port()));
    ASSERT_TRUE(arm.connect().ok());
    EXPECT_TRUE(sim.server.snapshot().servo_on);
  }
  const auto snap = sim.server.snapshot();
  EXPECT_FALSE(snap.servo_on);
  EXPECT_FALSE(snap.control_on);
}

TEST(MelfaClient, RandomFaultsGiveOnlyClearErrorsAndTheArmRecovers) {
  // Every fault kind at random on 10 % of the commands: each move either arrives or fails with
  // one of the documented error kinds and a message; after a reset the next move can run.
  MelfaSimFaults f;
  f.random_fault_probability = 0.1;
  f.random_seed = 3;
  Loopback sim(f);
  MelfaClient arm(clientOptions(sim.server.port()));
  int arrived = 0;
  for (int i = 0; i < 12; ++i) {
    const core::Pose& T = i % 2 ? targetA() : targetB();
    auto m = arm.moveTo(T);
    if (m.ok()) {
      ++arrived;
      expectAt(sim.server, T);
      continue;
    }
    const ErrorCode c = m.error().code;
    EXPECT_TRUE(c == ErrorCode::Timeout || c == ErrorCode::Io || c == ErrorCode::Protocol ||
                c == ErrorCode::Device)
        << m.error().message;
    EXPECT_FALSE(m.error().message.empty());
    arm.resetAlarm();  // may itself meet a fault; the next move reconnects if needed
  }
  EXPECT_GT(sim.server.snapshot().random_faults, 0) << "the run must actually inject faults";
  EXPECT_GT(arrived, 0);
}

TEST(MelfaClient, NoControllerIsAClearConnectError) {
  std::uint16_t port = 0;
  {
    Loopback gone;  // take a free port, then close it
    port = gone.server.port();
  }
  MelfaClient arm(clientOptions(port));
  auto c = arm.connect();
  ASSERT_FALSE(c.ok());
  EXPECT_TRUE(c.error().code == ErrorCode::Io || c.error().code == ErrorCode::Timeout);
  EXPECT_NE(c.error().message.find("melfa-sim"), std::string::npos) << c.error().message;
}

}  // namespace
}  // namespace phenoarm::devices
