// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_controller_sim.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/units.h"
#include "devices/arm/melfa_errors.h"

namespace phenoarm::devices {

namespace e = melfa_error;

namespace {

bool startsWith(std::string_view s, std::string_view p) {
  return s.substr(0, p.size()) == p;
}

bool parseSmallInt(std::string_view s, int& out) {
  if (s.empty() || s.size() > 4) return false;
  out = 0;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    out = out * 10 + (c - '0');
  }
  return true;
}

std::string fixed2(double v) {
  if (std::fabs(v) < 0.005) v = 0.0;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Straight-line MVS paths are checked and timed at this many samples.
constexpr int kLinearSamples = 64;

// The joint nearest `ref` among q and q +- 2 pi on J4 and J6 (keeps a linear path continuous).
JointVector nearestTurn(JointVector q, const JointVector& ref) {
  for (std::size_t i : {std::size_t{3}, std::size_t{5}}) {
    while (q[i] - ref[i] > core::kPi) q[i] -= 2 * core::kPi;
    while (q[i] - ref[i] < -core::kPi) q[i] += 2 * core::kPi;
  }
  return q;
}

int ikErrorNumber(IkFailure f) {
  switch (f) {
    case IkFailure::Unreachable:
      return e::kUnreachablePosition;
    case IkFailure::JointLimit:
      return e::kDestinationOutOfRange;
    case IkFailure::NoSuchConfiguration:
      return e::kPostureFlagsDisagree;
    case IkFailure::None:
      break;
  }
  return e::kIllegalPosition;
}

}  // namespace

MelfaControllerSim::MelfaControllerSim(MelfaSimOptions options)
    : opt_(std::move(options)),
      override_(std::clamp(opt_.initial_override, 1, 100)),
      joints_(opt_.start_joints) {
  rng_.seed(opt_.faults.random_seed);
  if (!(opt_.time_scale > 0)) opt_.time_scale = 1.0;
}

double MelfaControllerSim::simSeconds(Clock::time_point from, Clock::time_point to) const {
  return std::chrono::duration<double>(to - from).count() * opt_.time_scale;
}

MelfaControllerSim::Clock::time_point MelfaControllerSim::realAfter(Clock::time_point from,
                                                                    double sim_s) const {
  return from + std::chrono::duration_cast<Clock::duration>(
                    std::chrono::duration<double>(sim_s / opt_.time_scale));
}

void MelfaControllerSim::update(Clock::time_point now) {
  if (!move_) return;
  const double t = simSeconds(move_->start, now);
  if (t < move_->stop_after_s) return;
  joints_ = move_->motion.at(move_->stop_after_s);
  if (move_->alarm_at_end) latch(move_->alarm_at_end);
  move_.reset();
}

void MelfaControllerSim::latch(int number) {
  alarm_ = number;
  if (melfaErrorLevel(number) == 1) {  // high-level alarms (emergency stops) cut the servo
    servo_ = false;
    move_.reset();
  }
}

bool MelfaControllerSim::servoOn(Clock::time_point now) const {
  return servo_ && now >= servo_ready_at_;
}

JointVector MelfaControllerSim::joints(Clock::time_point now) {
  update(now);
  if (move_) return move_->motion.at(simSeconds(move_->start, now));
  return joints_;
}

core::Pose MelfaControllerSim::pose(Clock::time_point now) {
  return forwardKinematics(joints(now));
}

bool MelfaControllerSim::moving(Clock::time_point now) {
  update(now);
  return move_.has_value();
}

int MelfaControllerSim::alarm(Clock::time_point now) {
  update(now);
  return alarm_;
}

MelfaControllerSim::Snapshot MelfaControllerSim::snapshot(Clock::time_point now) {
  update(now);
  Snapshot s;
  s.commands = command_count_;
  s.control_on = control_;
  s.servo_on = servoOn(now);
  s.moving = move_.has_value();
  s.alarm = alarm_;
  s.random_faults = random_faults_;
  s.joints = joints(now);
  return s;
}

// Lower-case replies while an alarm is latched (melfa-r-protocol.md §7).
std::string MelfaControllerSim::ok(std::string_view answer) const {
  return std::string(alarm_ ? "Qok" : "QoK") + std::string(answer);
}

std::string MelfaControllerSim::err(int number) const {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d", number);
  return std::string(alarm_ ? "Qer" : "QeR") + buf;
}

void MelfaControllerSim::connectionClosed(Clock::time_point now, int connection) {
  update(now);
  if (control_owner_ == connection) control_ = false;
}

MelfaControllerSim::Response MelfaControllerSim::handle(std::string_view line,
                                                        Clock::time_point now, int connection) {
  update(now);
  connection_ = connection;
  const int n = ++command_count_;
  const MelfaSimFaults& f = opt_.faults;
  Response r;
  r.send_at = now;
  int random_kind = -1;  // 0 stall, 1 garbage, 2 drop, 3 alarm on the next move
  if (f.random_fault_probability > 0 &&
      std::uniform_real_distribution<double>(0, 1)(rng_) < f.random_fault_probability) {
    random_kind = static_cast<int>(rng_() % 4);
    ++random_faults_;
    if (random_kind == 3) random_alarm_next_move_ = true;
  }
  if (f.stall_at == n || random_kind == 0) {
    r.action = Action::Stall;
    return r;
  }
  if (f.garbage_reply_at == n || random_kind == 1) {
    r.reply = "#\x7f garbage \x01\x02";
  } else {
    auto req = decodeMelfaRequest(line);
    if (!req) {
      r.reply = err(e::kSimBadCommand);
    } else {
      std::string cmd = req->command;
      for (char& c : cmd) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      r = execute(cmd, now);
    }
  }
  r.send_at = std::max(r.send_at, now) + f.reply_delay;
  r.close_after = f.drop_after_commands == n || random_kind == 2;
  return r;
}

MelfaControllerSim::Response MelfaControllerSim::execute(const std::string& c,
                                                         Clock::time_point now) {
  Response r;
  r.send_at = now;
  auto reply = [&](std::string s) {
    r.reply = std::move(s);
    return r;
  };
  if (startsWith(c, "OPEN=")) {
    return reply(
        ok("3F;3F;7,0;3,5,A,1E,32,46,64;MB5;PRM;RV-3SD;CRnD-700;MELFA;26-12-17;"
           "Ver.SIM;ENG;COPYRIGHT(C) PHENOARM SIMULATOR;1;1;8;"));
  }
  if (c == "CLOSE") {
    if (control_owner_ == connection_) control_ = false;
    return reply(ok());
  }
  if (c == "CNTLON" || c == "CNTLOFF") {
    control_ = c == "CNTLON";
    control_owner_ = connection_;
    return reply(ok());
  }
  if (c == "STATE") return reply(ok(stateAnswer(now)));
  if (c == "PPOSF") return reply(ok(pposfAnswer(now)));
  if (c == "JPOSF") return reply(ok(jposfAnswer(now)));
  if (c == "OVRD") return reply(ok(std::to_string(override_)));
  if (c == "ERROR") {
    if (!alarm_) return reply(ok());
    char buf[32];
    std::snprintf(buf, sizeof buf, "%04d;%d", alarm_, melfaErrorLevel(alarm_));
    return reply(ok(buf));
  }
  if (startsWith(c, "ERRORMES")) {
    int no = 0;
    if (!parseSmallInt(std::string_view(c).substr(8), no)) return reply(err(e::kSimBadCommand));
    const std::string text = melfaErrorText(no);
    return reply(ok(text.empty() ? "Unknown error " + std::to_string(no) : text));
  }
  if (c == "RSTALRM") {
    alarm_ = 0;
    return reply(ok());
  }
  if (c == "STOP") {
    joints_ = joints(now);
    move_.reset();
    return reply(ok());
  }
  if (startsWith(c, "HNDON") || startsWith(c, "HNDOFF")) {
    const bool on = startsWith(c, "HNDON");
    int hand = 0;
    if (!parseSmallInt(std::string_view(c).substr(on ? 5 : 6), hand) || hand < 1 || hand > 2)
      return reply(err(e::kSimBadCommand));
    hands_[static_cast<std::size_t>(hand - 1)] = on ? 1 : 2;  // ON opens, as in Palatis SetHand
    return reply(ok());
  }
  if (c == "HNDSTS") {
    std::string s =
        "900;" + std::to_string(hands_[0]) + ";1;902;" + std::to_string(hands_[1]) + ";1";
    for (int k = 2; k < 8; ++k) s += ";-1;-1;-1";
    return reply(ok(s));
  }
  // Everything below needs the operation right.
  const bool exec2 = startsWith(c, "EXEC2=");
  const bool exec = !exec2 && startsWith(c, "EXEC");
  const bool starred = exec || exec2 || c == "SRVON" || c == "SRVOFF" || startsWith(c, "OVRD=");
  if (!starred) return reply(err(e::kSimBadCommand));
  if (!control_ || control_owner_ != connection_) return reply(err(e::kOperationDisabled));
  if (exec || exec2) return statement(c.substr(exec2 ? 6 : 4), exec2, now);
  if (c == "SRVON") {
    if (alarm_) return reply(err(e::kCannotExecuteDuringError));
    if (!servo_) {
      servo_ = true;
      servo_ready_at_ = realAfter(now, opt_.servo_on_time_s);
    }
    return reply(ok());
  }
  if (c == "SRVOFF") {
    joints_ = joints(now);
    move_.reset();
    servo_ = false;
    return reply(ok());
  }
  int v = 0;  // OVRD=<n>
  if (!parseSmallInt(std::string_view(c).substr(5), v) || v < 1 || v > 100)
    return reply(err(e::kSimBadCommand));
  override_ = v;
  return reply(ok());
}

MelfaControllerSim::Response MelfaControllerSim::statement(const std::string& s, bool wait_done,
                                                           Clock::time_point now) {
  Response r;
  r.send_at = now;
  const std::size_t eq = s.find('=');
  const bool is_var =
      eq != std::string::npos && eq > 0 && (s[0] == 'P' || s[0] == 'J') &&
      std::all_of(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(eq),
                  [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)); });
  if (is_var) {
    const std::string name = s.substr(0, eq);
    const std::string_view lit = std::string_view(s).substr(eq + 1);
    if (s[0] == 'P') {
      auto p = parsePositionLiteral(lit);
      if (!p) return r.reply = err(e::kSimBadCommand), r;
      positions_[name] = *p;
    } else {
      auto j = parseJointLiteral(lit);
      if (!j) return r.reply = err(e::kSimBadCommand), r;
      JointVector q{};
      for (std::size_t i = 0; i < 6; ++i) q[i] = (*j)[i] * core::kRadPerDeg;
      joint_vars_[name] = q;
    }
    r.reply = ok();
    return r;
  }
  if (startsWith(s, "MOV ") || startsWith(s, "MVS "))
    return move(s.substr(4), startsWith(s, "MVS "), wait_done, now);
  if (startsWith(s, "HOPEN ") || startsWith(s, "HCLOSE ")) {
    const bool open = startsWith(s, "HOPEN ");
    int hand = 0;
    if (!parseSmallInt(std::string_view(s).substr(open ? 6 : 7), hand) || hand < 1 || hand > 2)
      return r.reply = err(e::kSimBadCommand), r;
    hands_[static_cast<std::size_t>(hand - 1)] = open ? 1 : 2;
    r.reply = ok();
    return r;
  }
  r.reply = err(e::kSimBadCommand);
  return r;
}

MelfaControllerSim::Response MelfaControllerSim::move(const std::string& var, bool linear,
                                                      bool wait_done, Clock::time_point now) {
  Response r;
  r.send_at = now;
  if (alarm_) return r.reply = err(e::kCannotExecuteDuringError), r;
  if (!servoOn(now)) return r.reply = err(e::kServoOff), r;
  if (move_) return r.reply = err(e::kBusy), r;
  const auto refuse = [&](int number) {
    latch(number);  // out of range / unreachable targets latch an alarm until RSTALRM
    r.reply = err(number);
    return r;
  };

  std::vector<JointVector> path{joints_};
  double linear_length = 0;
  if (var.size() > 1 && var[0] == 'J' && joint_vars_.count(var)) {
    if (linear) return refuse(e::kIllegalPosition);  // MVS needs a Cartesian target
    const JointVector q = joint_vars_[var];
    if (!checkJointLimits(q)) return refuse(e::kDestinationOutOfRange);
    path.push_back(q);
  } else if (var.size() > 1 && var[0] == 'P' && positions_.count(var)) {
    const MelfaCartesian& p = positions_[var];
    const core::Pose target = toPose(p);
    const ArmConfiguration cfg = ArmConfiguration::fromFlags(p.fl1, p.fl2);
    const IkSolution goal = solveIk(target, cfg);
    if (!goal.ok()) return refuse(ikErrorNumber(goal.failure));
    if (!linear) {
      path.push_back(goal.q);
    } else {
      // MVS: a straight line in the start's configuration, checked at every sample.
      if (!configurationOf(joints_).sameBranch(cfg)) return refuse(e::kPostureFlagsDisagree);
      const core::Pose start = forwardKinematics(joints_);
      const Eigen::Quaterniond qa(start.linear()), qb(target.linear());
      linear_length = (target.translation() - start.translation()).norm();
      for (int k = 1; k <= kLinearSamples; ++k) {
        const double u = static_cast<double>(k) / kLinearSamples;
        core::Pose T = core::Pose::Identity();
        T.linear() = qa.slerp(u, qb).toRotationMatrix();
        T.translation() = start.translation() + u * (target.translation() - start.translation());
        ArmConfiguration c = cfg;
        c.turns = {};
        const IkSolution s = solveIk(T, c);
        JointVector q = s.ok() || s.failure == IkFailure::JointLimit ? nearestTurn(s.q, path.back())
                                                                     : JointVector{};
        if ((!s.ok() && s.failure != IkFailure::JointLimit) || !checkJointLimits(q))
          return refuse(k == kLinearSamples ? e::kDestinationOutOfRange
                                            : e::kIntermediateOutOfRange);
        path.push_back(q);
      }
    }
  } else {
    r.reply = err(e::kSimUndefinedVariable);
    return r;
  }

  ++move_count_;
  ActiveMove m{JointMotion(std::move(path), override_, linear_length), now, 0, 0};
  m.stop_after_s = m.motion.duration();
  if (opt_.faults.alarm_on_move == move_count_ || random_alarm_next_move_) {
    random_alarm_next_move_ = false;
    m.stop_after_s = m.motion.duration() / 2;
    m.alarm_at_end = e::kEmergencyStopPanel;
  }
  const Clock::time_point end = realAfter(now, m.stop_after_s);
  const int alarm_at_end = m.alarm_at_end;
  move_ = std::move(m);
  if (!wait_done) {
    r.reply = ok();
    return r;
  }
  // EXEC2 replies when the move has ended; the alarm (if any) is latched by then.
  r.send_at = end;
  if (alarm_at_end) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "Qer%04d", alarm_at_end);
    r.reply = buf;
  } else {
    r.reply = "QoK";
  }
  return r;
}

std::string MelfaControllerSim::stateAnswer(Clock::time_point now) {
  update(now);
  const int run = 0x01 | (control_ ? 0x80 : 0) | (servoOn(now) ? 0x20 : 0) | (move_ ? 0x40 : 0);
  const int stop = 0x10 | (move_ ? 0 : 0x02);
  char buf[160];
  std::snprintf(buf, sizeof buf, ";1;%d;0;%02X%02X%04d;1;1;;;;;;;;;REP;START;1;0", override_, run,
                stop, alarm_);
  return buf;
}

double MelfaControllerSim::tipSpeed(Clock::time_point now) {
  update(now);
  if (!move_) return 0.0;
  // Flange speed (mm/s) from a 10 ms (simulated) difference.
  const double t = simSeconds(move_->start, now);
  const Eigen::Vector3d a = forwardKinematics(move_->motion.at(t - 0.01)).translation();
  const Eigen::Vector3d b = forwardKinematics(move_->motion.at(t)).translation();
  return (b - a).norm() / 0.01 * 1e3;
}

std::string MelfaControllerSim::pposfAnswer(Clock::time_point now) {
  const JointVector q = joints(now);
  const MelfaCartesian p = fromPose(forwardKinematics(q), 0, 0);
  const ArmConfiguration cfg = configurationOf(q);
  const double speed = tipSpeed(now);
  return "X;" + fixed2(p.x_mm) + ";Y;" + fixed2(p.y_mm) + ";Z;" + fixed2(p.z_mm) + ";A;" +
         fixed2(p.a_deg) + ";B;" + fixed2(p.b_deg) + ";C;" + fixed2(p.c_deg) + ";;" +
         std::to_string(cfg.fl1()) + "," + std::to_string(cfg.fl2()) + ";" +
         std::to_string(override_) + ";" + fixed2(speed) + ";00000000";
}

std::string MelfaControllerSim::jposfAnswer(Clock::time_point now) {
  const JointVector q = joints(now);
  std::string s;
  for (std::size_t i = 0; i < 6; ++i)
    s += "J" + std::to_string(i + 1) + ";" + fixed2(q[i] / core::kRadPerDeg) + ";";
  return s + "****,****;" + std::to_string(override_) + ";" + fixed2(tipSpeed(now)) + ";00000000";
}

}  // namespace phenoarm::devices
