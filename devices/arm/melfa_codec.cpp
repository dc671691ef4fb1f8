// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_codec.h"

#include <cctype>
#include <charconv>
#include <cmath>

#include "core/pose.h"

namespace phenoarm::devices {

namespace {

using core::ErrorCode;
using core::makeError;

std::string_view stripTerminator(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

// Replies are quoted in messages; keep them short and printable.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char ch : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u > 0x7e) {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += ch;
    }
  }
  if (s.size() > 40) out += "...";
  return out + "\"";
}

// std::from_chars: independent of the process locale (the GUI may use a decimal comma).
bool parseDouble(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(out);
}

bool parseInt(std::string_view s, int& out, int base = 10) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return ec == std::errc() && end == s.data() + s.size();
}

std::string fixed2(double v) {
  if (std::fabs(v) < 0.005) v = 0.0;  // never "-0.00"
  char buf[400];  // the longest fixed-notation double (1.8e308) with two decimals fits
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

// A controller answer that breaks the protocol: Protocol, so callers tell it from bad input.
core::Error bad(std::string_view what, std::string_view answer) {
  return makeError(ErrorCode::Protocol,
                   "Malformed controller answer " + quote(answer) + ": " + std::string(what) +
                       ". Check that the controller speaks the R-protocol on this port.");
}

// Name/value pairs up to the first field that is not an axis name ("6,0", "****,****").
struct AxisPairs {
  std::vector<std::pair<std::string_view, double>> values;
  std::size_t next = 0;  ///< index of the first field after the pairs
};

core::Result<AxisPairs> readAxisPairs(const std::vector<std::string_view>& f,
                                      std::string_view answer) {
  AxisPairs out;
  std::size_t i = 0;
  while (i < f.size()) {
    if (f[i].empty()) {  // the manual's PPOSF example has an empty field before the flags
      ++i;
      continue;
    }
    const char c0 = f[i].front();
    if (!std::isalpha(static_cast<unsigned char>(c0)) || f[i].find(',') != std::string_view::npos)
      break;
    if (i + 1 >= f.size()) return bad("axis " + std::string(f[i]) + " has no value", answer);
    double v = 0;
    if (!parseDouble(f[i + 1], v))
      return bad("axis " + std::string(f[i]) + " value is not a number", answer);
    out.values.emplace_back(f[i], v);
    i += 2;
  }
  out.next = i;
  return out;
}

const double* findAxis(const AxisPairs& p, std::string_view name) {
  for (const auto& [n, v] : p.values)
    if (n == name) return &v;
  return nullptr;
}

// "<flags>;<ovrd>;<speed>;<hex>" after the pairs; flags parsing is left to the caller.
core::Status readTail(const std::vector<std::string_view>& f, std::size_t i,
                      std::string_view answer, int& ovrd, double& speed) {
  if (i + 2 >= f.size()) return bad("override and speed fields are missing (truncated)", answer);
  if (!parseInt(f[i + 1], ovrd)) return bad("override is not an integer", answer);
  if (!parseDouble(f[i + 2], speed)) return bad("speed is not a number", answer);
  return core::Ok{};
}

// Literal coordinates beyond 1 km (mm or degrees alike) are not a position: refuse them.
constexpr double kMaxLiteralMagnitude = 1e6;

core::Result<std::vector<double>> parseNumberList(std::string_view inner, std::string_view whole) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = inner.find(',', start);
    const std::string_view item = inner.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    double v = 0;
    if (!parseDouble(item, v) || std::fabs(v) > kMaxLiteralMagnitude)
      return makeError(ErrorCode::InvalidInput, "Bad number \"" + std::string(item).substr(0, 20) +
                                                    "\" in literal " + quote(whole) +
                                                    " (a number within +-1e6 is expected)");
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// Splits "(...)(...)" into its parenthesised groups; fails on anything else.
core::Result<std::vector<std::string_view>> groups(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] != '(') break;
    const std::size_t close = text.find(')', i);
    if (close == std::string_view::npos) break;
    out.push_back(text.substr(i + 1, close - i - 1));
    i = close + 1;
  }
  if (i != text.size() || out.empty())
    return makeError(ErrorCode::InvalidInput,
                     "Literal " + quote(text) + " is not of the form (a,b,...)(c,d)");
  return out;
}

}  // namespace

std::vector<std::string_view> splitMelfaFields(std::string_view answer) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= answer.size(); ++i) {
    if (i == answer.size() || answer[i] == ';' || answer[i] == '\x0b') {
      out.push_back(answer.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

core::Result<std::string> encodeMelfaRequest(int robot, int slot, std::string_view command) {
  if (robot < 0 || robot > 3)
    return makeError(ErrorCode::InvalidInput,
                     "Robot number " + std::to_string(robot) + " is outside 0..3.");
  if (slot < 0 || slot > 33)
    return makeError(ErrorCode::InvalidInput,
                     "Slot number " + std::to_string(slot) + " is outside 0..33.");
  if (command.empty())
    return makeError(ErrorCode::InvalidInput, "Empty controller command: give a command name.");
  for (char ch : command) {
    const auto u = static_cast<unsigned char>(ch);
    if ((u < 0x20 && u != 0x0b) || u > 0x7e)
      return makeError(ErrorCode::InvalidInput,
                       "Command " + quote(command) +
                           " holds a control or non-ASCII character; the controller takes ASCII "
                           "text terminated by CR only.");
  }
  std::string out = std::to_string(robot) + ";" + std::to_string(slot) + ";";
  out.append(command);
  if (out.size() > kMelfaMaxCommandBytes)
    return makeError(ErrorCode::InvalidInput, "Command of " + std::to_string(out.size()) +
                                                  " bytes is longer than the " +
                                                  std::to_string(kMelfaMaxCommandBytes) +
                                                  "-byte limit of the controller; shorten it.");
  out += '\r';
  return out;
}

core::Result<MelfaRequest> decodeMelfaRequest(std::string_view line) {
  line = stripTerminator(line);
  while (!line.empty() && line.front() == '\n') line.remove_prefix(1);  // LF of a CR+LF pair
  const std::size_t s1 = line.find(';');
  const std::size_t s2 = s1 == std::string_view::npos ? s1 : line.find(';', s1 + 1);
  MelfaRequest r;
  if (s2 == std::string_view::npos || !parseInt(line.substr(0, s1), r.robot) ||
      !parseInt(line.substr(s1 + 1, s2 - s1 - 1), r.slot))
    return makeError(ErrorCode::InvalidInput,
                     "Request " + quote(line) + " is not of the form <robot>;<slot>;<command>.");
  r.command = std::string(line.substr(s2 + 1));
  if (r.command.empty())
    return makeError(ErrorCode::InvalidInput, "Request " + quote(line) + " has no command.");
  return r;
}

core::Result<MelfaReply> decodeMelfaReply(std::string_view line) {
  line = stripTerminator(line);
  if (line.empty())
    return makeError(ErrorCode::Protocol,
                     "Empty reply from the controller (truncated or wrong terminator setting).");
  for (char ch : line) {
    const auto u = static_cast<unsigned char>(ch);
    if ((u < 0x20 && u != 0x0b) || u > 0x7e)
      return makeError(ErrorCode::Protocol, "Reply " + quote(line) +
                                                " holds a control or non-ASCII character; the "
                                                "connection is not speaking the R-protocol.");
  }
  if (line.size() < 3)
    return makeError(ErrorCode::Protocol,
                     "Truncated reply " + quote(line) + ": a reply starts with QoK or QeR.");
  auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  const std::string prefix = {lower(line[0]), lower(line[1]), lower(line[2])};
  MelfaReply r;
  r.answer = std::string(line.substr(3));
  r.alarm_latched = std::islower(static_cast<unsigned char>(line[2])) != 0;
  if (prefix == "qok") {
    r.ok = true;
    return r;
  }
  if (prefix != "qer")
    return makeError(ErrorCode::Protocol,
                     "Unknown reply " + quote(line) + ": a reply starts with QoK or QeR.");
  const std::string_view digits = std::string_view(r.answer).substr(0, r.answer.find(';'));
  if (!parseInt(digits, r.error_number) || digits.front() == '+' || r.error_number < 0)
    return makeError(ErrorCode::Protocol,
                     "Error reply " + quote(line) + " has no valid error number (truncated?).");
  return r;
}

core::Result<MelfaPositionAnswer> parsePposfAnswer(std::string_view answer) {
  const auto f = splitMelfaFields(answer);
  auto pairs = readAxisPairs(f, answer);
  if (!pairs) return pairs.error();
  MelfaPositionAnswer out;
  double* dst[6] = {&out.position.x_mm,  &out.position.y_mm,  &out.position.z_mm,
                    &out.position.a_deg, &out.position.b_deg, &out.position.c_deg};
  const char* names[6] = {"X", "Y", "Z", "A", "B", "C"};
  for (int k = 0; k < 6; ++k) {
    const double* v = findAxis(*pairs, names[k]);
    if (!v) return bad(std::string("axis ") + names[k] + " is missing", answer);
    *dst[k] = *v;
  }
  const std::size_t i = pairs->next;
  if (i >= f.size()) return bad("structure flags are missing (truncated)", answer);
  const std::size_t comma = f[i].find(',');
  if (comma == std::string_view::npos || !parseInt(f[i].substr(0, comma), out.position.fl1) ||
      !parseInt(f[i].substr(comma + 1), out.position.fl2))
    return bad("structure flags are not of the form FL1,FL2", answer);
  auto tail = readTail(f, i, answer, out.override_percent, out.speed_mm_s);
  if (!tail) return tail.error();
  return out;
}

core::Result<MelfaJointAnswer> parseJposfAnswer(std::string_view answer) {
  const auto f = splitMelfaFields(answer);
  auto pairs = readAxisPairs(f, answer);
  if (!pairs) return pairs.error();
  MelfaJointAnswer out;
  for (int k = 0; k < 6; ++k) {
    const std::string name = "J" + std::to_string(k + 1);
    const double* v = findAxis(*pairs, name);
    if (!v) return bad("joint " + name + " is missing", answer);
    out.joints_deg[static_cast<std::size_t>(k)] = *v;
  }
  const std::size_t i = pairs->next;
  if (i >= f.size() || f[i].find(',') == std::string_view::npos)
    return bad("flag field (****,****) is missing (truncated)", answer);
  auto tail = readTail(f, i, answer, out.override_percent, out.speed_mm_s);
  if (!tail) return tail.error();
  return out;
}

core::Result<MelfaStateAnswer> parseStateAnswer(std::string_view answer) {
  const auto f = splitMelfaFields(answer);
  if (f.size() < 5) return bad("fewer than 5 STATE fields (truncated)", answer);
  MelfaStateAnswer out;
  out.program = std::string(f[0]);
  if (!parseInt(f[2], out.override_percent)) return bad("override is not an integer", answer);
  const std::string_view st = f[4];
  if (st.size() < 5 || !parseInt(st.substr(0, 2), out.run_bits, 16) ||
      !parseInt(st.substr(2, 2), out.stop_bits, 16) || !parseInt(st.substr(4), out.error_number) ||
      out.run_bits < 0 || out.stop_bits < 0 || out.error_number < 0)
    return bad("status field is not <run 2 hex><stop 2 hex><error number>", answer);
  return out;
}

core::Result<std::optional<MelfaErrorAnswer>> parseErrorAnswer(std::string_view answer) {
  if (answer.empty()) return std::optional<MelfaErrorAnswer>{};
  const auto f = splitMelfaFields(answer);
  MelfaErrorAnswer e;
  if (!parseInt(f[0], e.number)) return bad("error number is not an integer", answer);
  if (f.size() < 2 || !parseInt(f[1], e.level)) return bad("error level is missing", answer);
  if (e.number == 0) return std::optional<MelfaErrorAnswer>{};
  return std::optional<MelfaErrorAnswer>{e};
}

core::Result<MelfaOpenAnswer> parseOpenAnswer(std::string_view answer) {
  auto f = splitMelfaFields(answer);
  while (!f.empty() && f.back().empty()) f.pop_back();
  if (f.size() < 8) return bad("fewer than 8 OPEN fields (truncated)", answer);
  MelfaOpenAnswer out;
  out.robot_type = std::string(f[6]);
  out.controller = std::string(f[7]);
  if (!parseInt(f.back(), out.task_max)) return bad("TASKMAX (last field) is not a number", answer);
  return out;
}

core::Result<int> parseOverrideAnswer(std::string_view answer) {
  int v = 0;
  if (!parseInt(answer, v) || v < 1 || v > 100) return bad("override is not 1..100", answer);
  return v;
}

core::Result<std::vector<MelfaHandState>> parseHandStatusAnswer(std::string_view answer) {
  auto f = splitMelfaFields(answer);
  while (!f.empty() && f.back().empty()) f.pop_back();
  if (f.empty() || f.size() % 3 != 0 || f.size() > 24)
    return bad("HNDSTS is not groups of <signal>;<state>;<solenoid>", answer);
  std::vector<MelfaHandState> out;
  for (std::size_t i = 0; i < f.size(); i += 3) {
    MelfaHandState h;
    if (!parseInt(f[i], h.signal) || !parseInt(f[i + 1], h.state) ||
        !parseInt(f[i + 2], h.solenoid))
      return bad("hand " + std::to_string(i / 3 + 1) + " has a non-integer field", answer);
    out.push_back(h);
  }
  return out;
}

std::string formatPositionLiteral(const MelfaCartesian& p) {
  return "(" + fixed2(p.x_mm) + "," + fixed2(p.y_mm) + "," + fixed2(p.z_mm) + "," +
         fixed2(p.a_deg) + "," + fixed2(p.b_deg) + "," + fixed2(p.c_deg) + ")(" +
         std::to_string(p.fl1) + "," + std::to_string(p.fl2) + ")";
}

std::string formatJointLiteral(const std::array<double, 6>& j) {
  std::string out = "(";
  for (std::size_t k = 0; k < 6; ++k) out += (k ? "," : "") + fixed2(j[k]);
  return out + ")";
}

core::Result<MelfaCartesian> parsePositionLiteral(std::string_view text) {
  auto g = groups(text);
  if (!g) return g.error();
  if (g->size() > 2)
    return makeError(ErrorCode::InvalidInput,
                     "Position literal " + quote(text) + " has more than two groups.");
  auto v = parseNumberList((*g)[0], text);
  if (!v) return v.error();
  if (v->size() < 6 || v->size() > 8)
    return makeError(ErrorCode::InvalidInput, "Position literal " + quote(text) +
                                                  " needs 6 to 8 coordinates (X..C[,L1,L2]).");
  MelfaCartesian p;
  p.x_mm = (*v)[0], p.y_mm = (*v)[1], p.z_mm = (*v)[2];
  p.a_deg = (*v)[3], p.b_deg = (*v)[4], p.c_deg = (*v)[5];
  if (g->size() == 2) {
    const std::string_view fl = (*g)[1];
    const std::size_t comma = fl.find(',');
    if (comma == std::string_view::npos || !parseInt(fl.substr(0, comma), p.fl1) ||
        !parseInt(fl.substr(comma + 1), p.fl2))
      return makeError(ErrorCode::InvalidInput,
                       "Position literal " + quote(text) + " has flags not of the form (FL1,FL2).");
  }
  return p;
}

core::Result<std::array<double, 6>> parseJointLiteral(std::string_view text) {
  auto g = groups(text);
  if (!g) return g.error();
  auto v = parseNumberList((*g)[0], text);
  if (!v) return v.error();
  if (g->size() != 1 || v->size() != 6)
    return makeError(ErrorCode::InvalidInput,
                     "Joint literal " + quote(text) + " needs exactly (J1,...,J6).");
  std::array<double, 6> out{};
  for (std::size_t k = 0; k < 6; ++k) out[k] = (*v)[k];
  return out;
}

core::Pose toPose(const MelfaCartesian& p) {
  return core::poseFromController({p.x_mm, p.y_mm, p.z_mm, p.a_deg, p.b_deg, p.c_deg});
}

MelfaCartesian fromPose(const core::Pose& T_base_flange, int fl1, int fl2) {
  const core::ControllerPose c = core::controllerFromPose(T_base_flange);
  MelfaCartesian p;
  p.x_mm = c.x_mm, p.y_mm = c.y_mm, p.z_mm = c.z_mm;
  p.a_deg = c.a_deg, p.b_deg = c.b_deg, p.c_deg = c.c_deg;
  p.fl1 = fl1;
  p.fl2 = fl2;
  return p;
}

}  // namespace phenoarm::devices
