// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <string_view>

#include "core/types.h"
#include "devices/arm/joint_motion.h"
#include "devices/arm/melfa_codec.h"
#include "devices/arm/rv3sd_kinematics.h"

/// The CRnD-700 controller's state machine for the R-protocol subset of melfa-r-protocol.md
/// §7, with fault injection. Pure: no sockets, time comes in as an argument.
namespace phenoarm::devices {

/// Faults, each injected once (counts are 1-based over the simulator's lifetime; 0 = off).
struct MelfaSimFaults {
  std::chrono::milliseconds reply_delay{0};  ///< added to every reply
  int drop_after_commands = 0;  ///< close the connection right after replying to command N
  int garbage_reply_at = 0;     ///< command N is not executed and answered with garbage
  int alarm_on_move = 0;        ///< motion command N stops halfway with emergency stop 0061
  int stall_at = 0;             ///< command N is swallowed: no reply ever
  /// Soak testing: each command draws one of stall, garbage, drop-after-reply or
  /// alarm-on-the-next-move with this probability (0 = off), from a generator seeded with
  /// random_seed, so a run can be repeated.
  double random_fault_probability = 0;
  unsigned random_seed = 1;
};

/// Simulator settings.
struct MelfaSimOptions {
  /// Simulated seconds per real second: 10 makes a 2 s move take 0.2 s (for tests).
  double time_scale = 1.0;
  double servo_on_time_s = 0.5;  ///< simulated time from SRVON until the servo bit is set
  int initial_override = 10;     ///< percent, as after a controller power-up
  /// Joints at power-up: a compact pose in front of the base (J2 0, J3 90 deg, J5 90 deg).
  JointVector start_joints{0, 0, 1.5707963267948966, 0, 1.5707963267948966, 0};
  MelfaSimFaults faults;
};

/// One simulated controller (one robot). Not thread-safe: the server serialises calls.
class MelfaControllerSim {
 public:
  using Clock = std::chrono::steady_clock;

  /// What the transport does with a request.
  enum class Action {
    Reply,  ///< send `reply` + CR at `send_at`
    Stall,  ///< send nothing
  };
  struct Response {
    Action action = Action::Reply;
    std::string reply;          ///< without the CR terminator
    Clock::time_point send_at;  ///< not before (reply delay, EXEC2 completion)
    bool close_after = false;   ///< drop the connection once the reply is sent
  };

  explicit MelfaControllerSim(MelfaSimOptions options = {});

  /// Handles one request line (terminator optional) received at `now` on `connection` (an id
  /// the transport gives each client; the operation right belongs to one connection).
  Response handle(std::string_view line, Clock::time_point now, int connection = 0);
  /// A connection went away: it loses the operation right if it held it; motion continues.
  void connectionClosed(Clock::time_point now, int connection = 0);

  /// Joint angles the simulated arm really has at `now` (interpolated during a move).
  JointVector joints(Clock::time_point now);
  /// T_base_flange the arm really has at `now`, metres.
  core::Pose pose(Clock::time_point now);
  bool moving(Clock::time_point now);
  /// The latched alarm number, 0 when none.
  int alarm(Clock::time_point now);
  int commandCount() const { return command_count_; }

  /// The controller flags at `now`, for tests and the simulator's own status.
  struct Snapshot {
    int commands = 0;  ///< requests received so far
    bool control_on = false;
    bool servo_on = false;
    bool moving = false;
    int alarm = 0;
    int random_faults = 0;  ///< random faults injected so far
    JointVector joints{};
  };
  Snapshot snapshot(Clock::time_point now);

 private:
  struct ActiveMove {
    JointMotion motion;
    Clock::time_point start;
    double stop_after_s;  ///< simulated seconds; < duration when an alarm cuts it short
    int alarm_at_end = 0;
  };

  void update(Clock::time_point now);
  double simSeconds(Clock::time_point from, Clock::time_point to) const;
  Clock::time_point realAfter(Clock::time_point from, double sim_s) const;
  std::string ok(std::string_view answer = {}) const;
  std::string err(int number) const;
  void latch(int number);
  bool servoOn(Clock::time_point now) const;

  Response execute(const std::string& cmd, Clock::time_point now);
  Response statement(const std::string& stmt, bool wait_done, Clock::time_point now);
  Response move(const std::string& var, bool linear, bool wait_done, Clock::time_point now);
  std::string stateAnswer(Clock::time_point now);
  std::string pposfAnswer(Clock::time_point now);
  double tipSpeed(Clock::time_point now);
  std::string jposfAnswer(Clock::time_point now);

  MelfaSimOptions opt_;
  int command_count_ = 0;
  int move_count_ = 0;
  std::mt19937 rng_;
  bool random_alarm_next_move_ = false;
  int random_faults_ = 0;
  bool control_ = false;
  int control_owner_ = 0;  ///< connection that holds the operation right
  int connection_ = 0;     ///< connection of the request being handled
  bool servo_ = false;
  Clock::time_point servo_ready_at_{};
  int override_ = 10;
  int alarm_ = 0;
  JointVector joints_{};
  std::optional<ActiveMove> move_;
  std::map<std::string, MelfaCartesian> positions_;
  std::map<std::string, JointVector> joint_vars_;
  std::array<int, 2> hands_{2, 2};  ///< 1 open, 2 closed
};

}  // namespace phenoarm::devices
