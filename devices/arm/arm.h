// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

#include "core/result.h"
#include "core/types.h"
#include "devices/arm/rv3sd_kinematics.h"

/// The arm interface the acquisition and the GUI use; backends: MelfaClient (the real
/// controller, or melfa-sim speaking the same protocol).
namespace phenoarm::devices {

/// What the controller reports about itself.
struct ArmStatus {
  bool connected = false;
  bool servo_on = false;
  bool moving = false;
  int alarm_number = 0;  ///< 0 = none
  int override_percent = 0;
};

/// How to move to a target.
struct MoveOptions {
  bool linear = false;  ///< straight line (MVS) instead of joint interpolation (MOV)
  /// Structure flags to send; when empty the driver picks the reachable configuration nearest
  /// to the current joints and refuses an unreachable target before sending it.
  std::optional<ArmConfiguration> configuration;
};

/// A robot arm driven synchronously with timeouts. All methods but requestStop() must be
/// called from one thread (the application's arm worker). Expected failures are values:
/// Timeout (no answer in time), Io (connection lost), Protocol (an undecodable or malformed
/// reply: wrong service on the port, protocol settings), Device (the controller refused or
/// raised an alarm), InvalidInput (unsafe or unreachable target), Cancelled (requestStop()).
/// Timeout, Io and Protocol leave the connection closed; the next call reconnects.
class Arm {
 public:
  virtual ~Arm() = default;

  /// Connects and makes the arm ready to move (operation right, override, servo on).
  virtual core::Status connect() = 0;
  /// Checks the target T_base_flange (metres) against the safety volume, sends it and returns
  /// when the arm stands at it and no alarm is pending.
  virtual core::Status moveTo(const core::Pose& T_base_flange, const MoveOptions& options = {}) = 0;
  /// The pose the arm actually has (read back from the controller), T_base_flange in metres.
  virtual core::Result<core::Pose> readPose() = 0;
  /// The joint angles the arm actually has, radians.
  virtual core::Result<JointVector> readJoints() = 0;
  /// Opens (true) or closes the gripper.
  virtual core::Status setGripper(bool open) = 0;
  /// True when the gripper reports open.
  virtual core::Result<bool> gripperOpen() = 0;
  /// Stops motion and turns the servo off (the GUI's Stop button).
  virtual core::Status stop() = 0;
  /// Clears a latched alarm and turns the servo back on; fails while the cause persists.
  virtual core::Status resetAlarm() = 0;
  /// Reads the controller's state.
  virtual core::Result<ArmStatus> status() = 0;
  /// Thread-safe: makes a running moveTo() stop the arm, turn the servo off and return
  /// Cancelled. The request latches: made while no move runs (between moves, during a
  /// capture), it makes the next moveTo() stop the arm, turn the servo off and return
  /// Cancelled without moving; every moveTo() does so until clearStop().
  virtual void requestStop() = 0;
  /// Forgets a requestStop(), so moves run again. From the arm thread, while no move runs;
  /// call it when new work starts (acquireSession() does), never to override a stop that
  /// belongs to the current work.
  virtual void clearStop() = 0;
  /// Servo off, release the operation right and close the connection. Idempotent.
  virtual core::Status shutdown() = 0;
};

}  // namespace phenoarm::devices
