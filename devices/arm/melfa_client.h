// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "devices/arm/arm.h"
#include "devices/arm/melfa_codec.h"
#include "devices/arm/safety_volume.h"

/// The Arm backend that speaks the MELFA R-protocol over TCP (melfa-r-protocol.md §6).
namespace phenoarm::devices {

/// Connection, timing and safety settings of a MelfaClient.
struct MelfaClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 10001;
  int robot = 1;
  std::string client_name = "PHENOARM";  ///< sent with OPEN=
  std::chrono::milliseconds connect_timeout{3000};
  std::chrono::milliseconds command_timeout{3000};  ///< per request, send to reply
  std::chrono::milliseconds servo_on_timeout{10000};
  std::chrono::milliseconds move_timeout{120000};  ///< a whole move, start to standstill
  /// Time between state polls while moving; never below 100 ms, the controller's pacing rule.
  std::chrono::milliseconds poll_interval{100};
  int override_percent = 10;  ///< set at connect; must pass the safety limit
  /// Wait for a move with EXEC2 (the controller replies when the move has ended, within
  /// move_timeout) instead of polling STATE. requestStop() cannot interrupt an EXEC2
  /// wait; a stop requested before it still cancels the move before it is sent.
  bool exec2_completion = false;
  int hand = 1;  ///< gripper hand number (HNDON<n>/HNDOFF<n>)
  /// Reached-pose tolerance: literals and PPOSF carry two decimals (0.01 mm, 0.01 deg).
  double position_tolerance_mm = 0.1;
  double angle_tolerance_deg = 0.1;
  SafetyConfig safety = defaultSafetyConfig();
};

/// Drives a CRnD-700 controller (or melfa-sim). One request in flight at a time; a timeout
/// (Timeout), lost connection (Io) or undecodable reply (Protocol) closes the socket, and the
/// next call reconnects (open / control on / override / servo on). Read-only queries are
/// retried once after reconnecting; motion commands are not. Destruction shuts down (servo
/// off, close).
class MelfaClient final : public Arm {
 public:
  explicit MelfaClient(MelfaClientOptions options);
  ~MelfaClient() override;
  MelfaClient(const MelfaClient&) = delete;
  MelfaClient& operator=(const MelfaClient&) = delete;

  core::Status connect() override;
  core::Status moveTo(const core::Pose& T_base_flange, const MoveOptions& options = {}) override;
  core::Result<core::Pose> readPose() override;
  core::Result<JointVector> readJoints() override;
  core::Status setGripper(bool open) override;
  core::Result<bool> gripperOpen() override;
  core::Status stop() override;
  core::Status resetAlarm() override;
  core::Result<ArmStatus> status() override;
  void requestStop() override { stop_requested_ = true; }
  void clearStop() override { stop_requested_ = false; }
  core::Status shutdown() override;

  /// Replaces the safety volume every later target is checked against (e.g. leaf imaging's,
  /// which lets the DSLR into the plant's box). Call from the arm's thread, between moves.
  void setSafety(SafetyConfig safety) { opt_.safety = std::move(safety); }
  /// The safety volume in force.
  const SafetyConfig& safety() const { return opt_.safety; }

  /// How many times a TCP connection was set up (1 after connect(); more after reconnects).
  int connectionCount() const { return connections_; }
  /// The robot type from the OPEN reply (e.g. "RV-3SD"); empty before connecting.
  const std::string& robotType() const { return robot_type_; }

 private:
  struct Impl;

  core::Status ensureConnected();
  core::Status openSession();
  core::Status waitServoOn();
  void closeSocket();
  /// One request/response; transport failures close the socket.
  core::Result<MelfaReply> exchange(int slot, const std::string& command,
                                    std::chrono::milliseconds timeout);
  core::Result<MelfaReply> exchange(int slot, const std::string& command) {
    return exchange(slot, command, opt_.command_timeout);
  }
  /// exchange() plus: an error reply becomes a Device error with the controller's message.
  core::Result<MelfaReply> request(int slot, const std::string& command,
                                   std::chrono::milliseconds timeout);
  core::Result<MelfaReply> request(int slot, const std::string& command) {
    return request(slot, command, opt_.command_timeout);
  }
  core::Status checkArrived(const core::Pose& target, int& idle_polls, bool& arrived);
  /// request() for read-only commands: reconnect and retry once after a transport failure.
  core::Result<MelfaReply> query(const std::string& command);
  core::Result<MelfaStateAnswer> readState();
  core::Error alarmError(int number, const std::string& context);
  std::string errorText(int number);
  core::Status waitForArrival(const core::Pose& target);
  core::Status stopAndServoOff();
  /// The Cancelled error of a latched stop request, after stopping the arm and turning its
  /// servo off when connected; `when` says at which step of moveTo() it was seen.
  core::Error cancelledByStop(const std::string& when);

  MelfaClientOptions opt_;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_requested_{false};
  int connections_ = 0;
  bool session_ready_ = false;
  std::string robot_type_;
};

}  // namespace phenoarm::devices
