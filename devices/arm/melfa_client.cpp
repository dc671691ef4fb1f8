// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_client.h"

#include <boost/asio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/units.h"
#include "devices/arm/melfa_errors.h"

namespace phenoarm::devices {

namespace asio = boost::asio;
using asio::ip::tcp;
using core::ErrorCode;
using core::makeError;
using std::chrono::milliseconds;

namespace {

constexpr milliseconds kMinPollInterval{100};  // melfa-r-protocol.md §2 pacing
constexpr const char* kTargetVariable = "PPHENO";

std::string ms(milliseconds t) {
  return std::to_string(t.count()) + " ms";
}

std::string errorNumber(int n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d", n);
  return buf;
}

}  // namespace

struct MelfaClient::Impl {
  asio::io_context io;
  tcp::socket socket{io};
  asio::streambuf buffer{64 * 1024};

  // Runs the io_context until `done` or the timeout; on timeout the socket is closed, which
  // cancels the operation, and the handlers are drained so no callback outlives this call.
  bool runFor(milliseconds timeout, const bool& done) {
    io.restart();
    io.run_for(timeout);
    if (done) return true;
    boost::system::error_code ignored;
    socket.close(ignored);
    io.restart();
    io.run();
    return false;
  }
};

MelfaClient::MelfaClient(MelfaClientOptions options)
    : opt_(std::move(options)), impl_(std::make_unique<Impl>()) {
  opt_.poll_interval = std::max(opt_.poll_interval, kMinPollInterval);
}

MelfaClient::~MelfaClient() {
  shutdown();
}

void MelfaClient::closeSocket() {
  boost::system::error_code ignored;
  impl_->socket.shutdown(tcp::socket::shutdown_both, ignored);
  impl_->socket.close(ignored);
  impl_->buffer.consume(impl_->buffer.size());
  session_ready_ = false;
}

core::Result<MelfaReply> MelfaClient::exchange(int slot, const std::string& command,
                                               milliseconds timeout) {
  const std::string where = opt_.host + ":" + std::to_string(opt_.port);
  if (!impl_->socket.is_open())
    return makeError(ErrorCode::Io, "Not connected to the arm controller at " + where + ".");
  auto wire = encodeMelfaRequest(opt_.robot, slot, command);
  if (!wire) return wire.error();
  bool done = false;
  boost::system::error_code ec;
  std::size_t n = 0;
  asio::async_write(impl_->socket, asio::buffer(*wire),
                    [&](boost::system::error_code wec, std::size_t) {
                      if (wec) {
                        ec = wec;
                        done = true;
                        return;
                      }
                      asio::async_read_until(impl_->socket, impl_->buffer, '\r',
                                             [&](boost::system::error_code rec, std::size_t k) {
                                               ec = rec;
                                               n = k;
                                               done = true;
                                             });
                    });
  if (!impl_->runFor(timeout, done)) {
    closeSocket();  // a late reply would be taken for the next command's
    return makeError(ErrorCode::Timeout,
                     "The arm controller at " + where + " did not answer \"" + command +
                         "\" within " + ms(timeout) +
                         "; the connection was closed and is re-opened on the next command.");
  }
  if (ec) {
    closeSocket();
    return makeError(ErrorCode::Io, "Connection to the arm controller at " + where +
                                        " lost during \"" + command + "\": " + ec.message() +
                                        ". It is re-opened on the next command.");
  }
  std::string line(asio::buffers_begin(impl_->buffer.data()),
                   asio::buffers_begin(impl_->buffer.data()) + static_cast<std::ptrdiff_t>(n));
  impl_->buffer.consume(n);
  if (!line.empty() && line.front() == '\n') line.erase(0, 1);  // LF of a CR+LF terminator
  auto reply = decodeMelfaReply(line);
  if (!reply) {
    closeSocket();  // the stream can no longer be trusted to be in step
    return makeError(
        ErrorCode::Protocol,
        "Reply to \"" + command + "\" from " + where + " is unusable: " + reply.error().message +
            " The connection was closed and is re-opened on the next command. If "
            "this repeats, check the controller's protocol settings and that port " +
            std::to_string(opt_.port) + " is its R-protocol port, not another service.");
  }
  return reply;
}

std::string MelfaClient::errorText(int number) {
  std::string text = melfaErrorText(number);
  if (!text.empty()) return text;
  // Not in the table: ask the controller (its answer is the text).
  auto r = exchange(1, "ERRORMES" + std::to_string(number));
  if (r && r->ok && !r->answer.empty()) return r->answer;
  return "no text known";
}

core::Result<MelfaReply> MelfaClient::request(int slot, const std::string& command,
                                              milliseconds timeout) {
  auto r = exchange(slot, command, timeout);
  if (!r || r->ok) return r;
  std::string msg = "The arm controller refused \"" + command + "\" with error " +
                    errorNumber(r->error_number) + " (" + errorText(r->error_number) + ")";
  if (r->alarm_latched) msg += "; an alarm is latched: remove its cause, then reset the alarm";
  return makeError(ErrorCode::Device, msg + ".");
}

core::Result<MelfaReply> MelfaClient::query(const std::string& command) {
  if (auto c = ensureConnected(); !c) return c.error();
  auto r = request(1, command);
  if (r || impl_->socket.is_open()) return r;    // a controller refusal is not retried
  if (auto c = ensureConnected(); !c) return r;  // report the original failure
  return request(1, command);
}

core::Result<MelfaStateAnswer> MelfaClient::readState() {
  auto r = query("STATE");
  if (!r) return r.error();
  return parseStateAnswer(r->answer);
}

core::Error MelfaClient::alarmError(int number, const std::string& context) {
  return makeError(ErrorCode::Device, "Arm controller alarm " + errorNumber(number) + " (" +
                                          errorText(number) + ", level " +
                                          std::to_string(melfaErrorLevel(number)) + ") " + context +
                                          ". Remove the cause, then reset the alarm.");
}

core::Status MelfaClient::ensureConnected() {
  if (impl_->socket.is_open() && session_ready_) return core::Ok{};
  closeSocket();
  const std::string where = opt_.host + ":" + std::to_string(opt_.port);
  bool done = false;
  boost::system::error_code ec;
  tcp::resolver resolver(impl_->io);
  resolver.async_resolve(opt_.host, std::to_string(opt_.port),
                         [&](boost::system::error_code rec, tcp::resolver::results_type results) {
                           if (rec) {
                             ec = rec;
                             done = true;
                             return;
                           }
                           asio::async_connect(
                               impl_->socket, results,
                               [&](boost::system::error_code cec, const tcp::endpoint&) {
                                 ec = cec;
                                 done = true;
                               });
                         });
  if (!impl_->runFor(opt_.connect_timeout, done)) {
    resolver.cancel();
    closeSocket();
    return makeError(ErrorCode::Timeout, "No connection to the arm controller at " + where +
                                             " within " + ms(opt_.connect_timeout) +
                                             "; check the address, the cable and that the "
                                             "controller (or melfa-sim) is running.");
  }
  if (ec) {
    closeSocket();
    return makeError(ErrorCode::Io, "Cannot connect to the arm controller at " + where + ": " +
                                        ec.message() +
                                        ". Check the address and port, and that "
                                        "the controller (or melfa-sim) is running.");
  }
  boost::system::error_code ignored;
  impl_->socket.set_option(tcp::no_delay(true), ignored);
  ++connections_;
  if (auto s = openSession(); !s) {
    closeSocket();
    return s;
  }
  session_ready_ = true;
  return core::Ok{};
}

// melfa-r-protocol.md §6.1: OPEN, CNTLON, STATE (recover a pending error), OVRD, SRVON.
core::Status MelfaClient::openSession() {
  if (auto s = checkSafeOverride(opt_.safety, opt_.override_percent); !s) return s;
  auto open = request(1, "OPEN=" + opt_.client_name);
  if (!open) return open.error();
  auto info = parseOpenAnswer(open->answer);
  if (!info) return info.error();
  robot_type_ = info->robot_type;
  if (auto r = request(1, "CNTLON"); !r) return r.error();
  auto st = request(1, "STATE");
  if (!st) return st.error();
  auto state = parseStateAnswer(st->answer);
  if (!state) return state.error();
  if (state->error_number != 0 || st->alarm_latched) {
    // A pending alarm (e.g. from a refused target before a reconnect): reset it once.
    if (auto r = request(1, "RSTALRM"); !r) return r.error();
    auto er = request(1, "ERROR");
    if (!er) return er.error();
    auto still = parseErrorAnswer(er->answer);
    if (!still) return still.error();
    if (still->has_value())
      return alarmError((*still)->number, "persists after a reset at connect");
  }
  if (auto r = request(1, "OVRD=" + std::to_string(opt_.override_percent)); !r) return r.error();
  if (auto r = request(1, "SRVON"); !r) return r.error();
  return waitServoOn();
}

core::Status MelfaClient::waitServoOn() {
  const auto deadline = std::chrono::steady_clock::now() + opt_.servo_on_timeout;
  while (true) {
    auto st = request(1, "STATE");
    if (!st) return st.error();
    auto state = parseStateAnswer(st->answer);
    if (!state) return state.error();
    if (state->error_number != 0)
      return alarmError(state->error_number, "while turning the servo on");
    if (state->servoOn()) return core::Ok{};
    if (std::chrono::steady_clock::now() >= deadline)
      return makeError(ErrorCode::Timeout, "The arm servo did not come on within " +
                                               ms(opt_.servo_on_timeout) +
                                               "; check the emergency stops and the controller.");
    std::this_thread::sleep_for(opt_.poll_interval);
  }
}

core::Status MelfaClient::connect() {
  return ensureConnected();
}

core::Status MelfaClient::moveTo(const core::Pose& T, const MoveOptions& options) {
  // A stop requested before this move (between moves, during a capture) still holds.
  if (stop_requested_) return cancelledByStop("before the move started");
  if (auto s = checkSafeTarget(opt_.safety, T); !s) return s;
  if (auto c = ensureConnected(); !c) return c;
  ArmConfiguration config;
  if (options.configuration) {
    config = *options.configuration;
  } else {
    auto now = readJoints();
    if (!now) return now.error();
    const auto solutions = allIkSolutions(T);
    if (solutions.empty())
      return makeError(ErrorCode::InvalidInput,
                       "Target refused: " + solveIk(T, ArmConfiguration{}).message);
    // The configuration nearest the current joints, weighted by joint time (slow joints count
    // more).
    const JointLimits& lim = rv3sdJointLimits();
    double best = 1e300;
    for (const JointVector& q : solutions) {
      double cost = 0;
      for (std::size_t i = 0; i < 6; ++i)
        cost += std::fabs(q[i] - (*now)[i]) / lim.max_speed_rad_s[i];
      if (cost < best) {
        best = cost;
        config = configurationOf(q);
      }
    }
  }
  // The last point before the arm is commanded: a stop requested while planning wins.
  if (stop_requested_) return cancelledByStop("before the move was sent");
  const MelfaCartesian target = fromPose(T, config.fl1(), config.fl2());
  const std::string var = kTargetVariable;
  if (auto r = request(kMelfaEditSlot, "EXEC" + var + "=" + formatPositionLiteral(target)); !r)
    return r.error();
  const std::string motion = std::string(options.linear ? "MVS " : "MOV ") + var;
  const core::Pose sent = toPose(*parsePositionLiteral(formatPositionLiteral(target)));
  if (opt_.exec2_completion) {
    // melfa-r-protocol.md §6.2: the EXEC2 reply comes when the move ends.
    if (auto r = request(kMelfaEditSlot, "EXEC2=" + motion, opt_.move_timeout); !r)
      return r.error();
    int idle = 0;
    bool arrived = false;
    if (auto s = checkArrived(sent, idle, arrived); !s) return s;
    if (!arrived)
      return makeError(ErrorCode::Device,
                       "EXEC2 reported the move done, but the arm is not at "
                       "the target; check the controller.");
    return core::Ok{};
  }
  if (auto r = request(kMelfaEditSlot, "EXEC" + motion); !r) return r.error();
  return waitForArrival(sent);
}

// One completion check: STATE (alarm, running, servo), then PPOSF against the target and a
// bare ERROR. Sets `arrived` when the arm stands at the target with no error pending.
core::Status MelfaClient::checkArrived(const core::Pose& target, int& idle_polls, bool& arrived) {
  // Standing still short of the target with no alarm means someone else stopped the move
  // (teach pendant, another client); a few polls of grace cover a move not yet started.
  constexpr int kMaxIdlePolls = 5;
  arrived = false;
  auto state = readState();
  if (!state) return state.error();
  if (state->error_number != 0) return alarmError(state->error_number, "during the move");
  if (state->running()) {
    idle_polls = 0;
    return core::Ok{};
  }
  auto pose = readPose();
  if (!pose) return pose.error();
  const double d_mm = (pose->translation() - target.translation()).norm() * core::kMmPerM;
  const double a_deg =
      Eigen::AngleAxisd(pose->linear().transpose() * target.linear()).angle() * core::kDegPerRad;
  if (d_mm <= opt_.position_tolerance_mm && a_deg <= opt_.angle_tolerance_deg) {
    auto er = query("ERROR");
    if (!er) return er.error();
    auto e = parseErrorAnswer(er->answer);
    if (!e) return e.error();
    if (e->has_value()) return alarmError((*e)->number, "at the end of the move");
    arrived = true;
    return core::Ok{};
  }
  char where[160];
  std::snprintf(where, sizeof where, "%.1f mm and %.2f deg from the target", d_mm, a_deg);
  if (!state->servoOn())
    return makeError(
        ErrorCode::Device,
        std::string("The arm servo went off during the move; the arm stands ") + where + ".");
  if (++idle_polls >= kMaxIdlePolls)
    return makeError(ErrorCode::Device,
                     std::string("The arm stopped without an alarm ") + where +
                         " (stopped from the teach pendant or another client?); move again.");
  return core::Ok{};
}

// melfa-r-protocol.md §6.2 (polling form), no faster than every 100 ms.
core::Status MelfaClient::waitForArrival(const core::Pose& target) {
  const auto deadline = std::chrono::steady_clock::now() + opt_.move_timeout;
  int idle_polls = 0;
  while (true) {
    std::this_thread::sleep_for(opt_.poll_interval);
    if (stop_requested_) return cancelledByStop("during the move");
    bool arrived = false;
    if (auto s = checkArrived(target, idle_polls, arrived); !s) return s;
    if (arrived) return core::Ok{};
    if (std::chrono::steady_clock::now() >= deadline) {
      stopAndServoOff();
      return makeError(ErrorCode::Timeout, "The arm did not reach its target within " +
                                               ms(opt_.move_timeout) +
                                               "; it was stopped and its servo turned off.");
    }
  }
}

core::Result<core::Pose> MelfaClient::readPose() {
  auto r = query("PPOSF");
  if (!r) return r.error();
  auto p = parsePposfAnswer(r->answer);
  if (!p) return p.error();
  return toPose(p->position);
}

core::Result<JointVector> MelfaClient::readJoints() {
  auto r = query("JPOSF");
  if (!r) return r.error();
  auto j = parseJposfAnswer(r->answer);
  if (!j) return j.error();
  JointVector q{};
  for (std::size_t i = 0; i < 6; ++i) q[i] = j->joints_deg[i] * core::kRadPerDeg;
  return q;
}

core::Status MelfaClient::setGripper(bool open) {
  if (auto c = ensureConnected(); !c) return c;
  auto r = request(1, (open ? "HNDON" : "HNDOFF") + std::to_string(opt_.hand));
  if (!r) return r.error();
  return core::Ok{};
}

core::Result<bool> MelfaClient::gripperOpen() {
  auto r = query("HNDSTS");
  if (!r) return r.error();
  auto hands = parseHandStatusAnswer(r->answer);
  if (!hands) return hands.error();
  if (opt_.hand < 1 || static_cast<std::size_t>(opt_.hand) > hands->size() ||
      (*hands)[static_cast<std::size_t>(opt_.hand - 1)].state < 0)
    return makeError(ErrorCode::Device,
                     "The controller reports no hand " + std::to_string(opt_.hand) + ".");
  return (*hands)[static_cast<std::size_t>(opt_.hand - 1)].state == 1;
}

core::Status MelfaClient::stopAndServoOff() {
  if (!impl_->socket.is_open()) return makeError(ErrorCode::Io, "not connected");
  auto a = request(1, "STOP");
  auto b = request(1, "SRVOFF");
  if (!a) return a.error();
  if (!b) return b.error();
  return core::Ok{};
}

core::Error MelfaClient::cancelledByStop(const std::string& when) {
  // Only an open connection can carry STOP; without one nothing of ours is running.
  const bool connected = impl_->socket.is_open();
  const core::Status s = connected ? stopAndServoOff() : core::Status(core::Ok{});
  std::string msg = "Move cancelled " + when + " by a stop request: ";
  if (!connected)
    msg += "nothing was sent (not connected).";
  else if (s)
    msg += "the arm was stopped and its servo turned off.";
  else
    msg += "stopping the arm failed: " + s.error().message;
  return makeError(ErrorCode::Cancelled,
                   msg +
                       " Moves stay refused until the stop is cleared (starting a "
                       "new acquisition does, or Arm::clearStop()).");
}

core::Status MelfaClient::stop() {
  if (auto c = ensureConnected(); !c) return c;
  return stopAndServoOff();
}

core::Status MelfaClient::resetAlarm() {
  if (auto c = ensureConnected(); !c) return c;
  if (auto r = request(1, "RSTALRM"); !r) return r.error();
  auto er = query("ERROR");
  if (!er) return er.error();
  auto e = parseErrorAnswer(er->answer);
  if (!e) return e.error();
  if (e->has_value()) return alarmError((*e)->number, "persists after the reset");
  auto state = readState();
  if (!state) return state.error();
  if (state->servoOn()) return core::Ok{};
  if (auto r = request(1, "SRVON"); !r) return r.error();
  return waitServoOn();
}

core::Result<ArmStatus> MelfaClient::status() {
  auto state = readState();
  if (!state) return state.error();
  ArmStatus s;
  s.connected = true;
  s.servo_on = state->servoOn();
  s.moving = state->running();
  s.alarm_number = state->error_number;
  s.override_percent = state->override_percent;
  return s;
}

// melfa-r-protocol.md §6.5: SRVOFF, CNTLOFF, CLOSE, close the socket.
core::Status MelfaClient::shutdown() {
  if (!impl_ || !impl_->socket.is_open()) return core::Ok{};
  core::Status first = core::Ok{};
  for (const char* c : {"SRVOFF", "CNTLOFF", "CLOSE"}) {
    auto r = exchange(1, c);
    if (!r && first) first = r.error();
    if (!impl_->socket.is_open()) break;
  }
  closeSocket();
  return first;
}

}  // namespace phenoarm::devices
