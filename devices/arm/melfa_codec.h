// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "core/types.h"

/// Pure encoder/decoder of the MELFA R-protocol text subset (docs: melfa-r-protocol.md).
/// No sockets here; controller units (mm, degrees) live only in these types and are converted
/// to metres/radians by toPose()/fromPose().
namespace phenoarm::devices {

/// Longest request the controller accepts, in bytes, terminator excluded [M§3.1].
inline constexpr std::size_t kMelfaMaxCommandBytes = 255;
/// The edit slot (TASKMAX + 1 with the default TASKMAX 8) used for EXEC [M§3.3.1].
inline constexpr int kMelfaEditSlot = 9;

/// A decoded request line "<robot>;<slot>;<command>" (what the controller receives).
struct MelfaRequest {
  int robot = 1;
  int slot = 1;
  std::string command;  ///< e.g. "EXECMOV P1", without the terminator
};

/// Encodes `robot;slot;command` followed by CR. Fails with InvalidInput when robot is outside
/// 0..3, slot outside 0..33, the command is empty, holds a control character (CR, LF, ...) or
/// non-ASCII byte, or the request without the CR is longer than kMelfaMaxCommandBytes.
core::Result<std::string> encodeMelfaRequest(int robot, int slot, std::string_view command);

/// Decodes one request line (a trailing CR/LF is ignored); the inverse of encodeMelfaRequest.
core::Result<MelfaRequest> decodeMelfaRequest(std::string_view line);

/// A decoded reply. The first three characters decide success, ignoring case ("QoK"/"QeR");
/// a lower-case third character ("Qok", "Qer") means the controller has an alarm latched.
struct MelfaReply {
  bool ok = false;             ///< QoK (any case) = success, QeR (any case) = failure
  bool alarm_latched = false;  ///< lower-case form: send ERROR, then RSTALRM when resolved
  int error_number = 0;        ///< failures only: the digits after the prefix
  std::string answer;          ///< everything after the 3-character prefix
};

/// Decodes one reply line (a trailing CR/LF is ignored). Fails with Protocol for an empty,
/// truncated (shorter than 3 characters, or a failure without its error number), unknown-prefix
/// or control-character-holding reply; the message quotes the (shortened) reply.
core::Result<MelfaReply> decodeMelfaReply(std::string_view line);

/// A Cartesian position in controller units, as PPOSF reports it and P literals carry it.
struct MelfaCartesian {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double a_deg = 0, b_deg = 0, c_deg = 0;  ///< R = Rz(C) Ry(B) Rx(A)
  int fl1 = 7;  ///< structure flags: 0x04 Right, 0x02 Above, 0x01 NonFlip
  int fl2 = 0;  ///< signed 4-bit turn count per joint, J1 in the lowest nibble
};

/// PPOSF answer: the position plus the trailing status fields.
struct MelfaPositionAnswer {
  MelfaCartesian position;
  int override_percent = 0;
  double speed_mm_s = 0;  ///< tip speed; 0.00 when the arm stands still
};

/// JPOSF answer: joint angles in degrees, J1 first.
struct MelfaJointAnswer {
  std::array<double, 6> joints_deg{};
  int override_percent = 0;
  double speed_mm_s = 0;
};

/// STATE answer, the fields this program uses [M§5.2.70].
struct MelfaStateAnswer {
  std::string program;
  int override_percent = 0;
  int run_bits = 0;   ///< run byte: 0x80 operation enabled, 0x40 RUN, 0x20 servo ON
  int stop_bits = 0;  ///< stop byte: 0x01 EMG stop, 0x02 STOP, ...
  int error_number = 0;
  bool operationEnabled() const { return (run_bits & 0x80) != 0; }
  bool running() const { return (run_bits & 0x40) != 0; }
  bool servoOn() const { return (run_bits & 0x20) != 0; }
};

/// ERROR answer: no error (bare QoK) or number and level (1 high, 2 low, 3 caution).
struct MelfaErrorAnswer {
  int number = 0;
  int level = 0;
};

/// OPEN answer, the fields this program keeps.
struct MelfaOpenAnswer {
  std::string robot_type;  ///< e.g. "RV-3SD"
  std::string controller;  ///< e.g. "CRnD-700"
  int task_max = 0;
};

/// One hand of HNDSTS: signal number, 1 open / 2 closed, -1 when unused.
struct MelfaHandState {
  int signal = -1;
  int state = -1;
  int solenoid = -1;
};

/// Parses a PPOSF answer "X;290.62;Y;...;C;179.93;L1;0.00;;6,0;100;0.00;00000000". X, Y, Z,
/// A, B, C are required (extra axes such as L1 are skipped). Fails with Protocol naming the
/// missing or bad field; so do all the answer parsers below (the answer came from the controller).
core::Result<MelfaPositionAnswer> parsePposfAnswer(std::string_view answer);
/// Parses a JPOSF answer "J1;...;J6;...;****,****;<ovrd>;<speed>;<hex>"; J1..J6 required.
core::Result<MelfaJointAnswer> parseJposfAnswer(std::string_view answer);
/// Parses a STATE answer; needs at least the first five fields.
core::Result<MelfaStateAnswer> parseStateAnswer(std::string_view answer);
/// Parses an ERROR answer: "" is no error (nullopt), "4140;2" is number 4140 level 2.
core::Result<std::optional<MelfaErrorAnswer>> parseErrorAnswer(std::string_view answer);
/// Parses an OPEN answer (robot type, controller, TASKMAX).
core::Result<MelfaOpenAnswer> parseOpenAnswer(std::string_view answer);
/// Parses an override answer "50" (1..100).
core::Result<int> parseOverrideAnswer(std::string_view answer);
/// Parses an HNDSTS answer: up to 8 groups of three numbers.
core::Result<std::vector<MelfaHandState>> parseHandStatusAnswer(std::string_view answer);

/// Formats a position literal "(x,y,z,a,b,c)(fl1,fl2)", two decimals.
std::string formatPositionLiteral(const MelfaCartesian& p);
/// Formats a joint literal "(j1,...,j6)" in degrees, two decimals.
std::string formatJointLiteral(const std::array<double, 6>& joints_deg);
/// Parses "(x,y,z,a,b,c[,l1,l2])[(fl1,fl2)]"; flags default to 7,0 when absent.
core::Result<MelfaCartesian> parsePositionLiteral(std::string_view text);
/// Parses "(j1,...,j6)" in degrees.
core::Result<std::array<double, 6>> parseJointLiteral(std::string_view text);

/// T_base_flange (metres) from a controller position; flags are not part of a Pose.
core::Pose toPose(const MelfaCartesian& p);
/// The controller position of T_base_flange with the given structure flags.
MelfaCartesian fromPose(const core::Pose& T_base_flange, int fl1 = 7, int fl2 = 0);

/// Splits an answer at ';' and VT (0x0B), keeping empty fields.
std::vector<std::string_view> splitMelfaFields(std::string_view answer);

}  // namespace phenoarm::devices
