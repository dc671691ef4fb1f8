// SPDX-License-Identifier: GPL-3.0-or-later
// melfa-sim: a simulated RV-3SD on a CRnD-700 controller, speaking the R-protocol over TCP.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "devices/arm/melfa_sim_server.h"

namespace {

using phenoarm::devices::MelfaSimServerOptions;

void usage(std::ostream& out) {
  out << "Usage: melfa-sim [options]\n"
         "  --bind ADDR          listen address (default 127.0.0.1)\n"
         "  --port N             TCP port, 0 = any free one (default 10001)\n"
         "  --time-scale X       simulated seconds per real second (default 1; 10 = 10x faster)\n"
         "  --override N         speed override at power-up, 1..100 (default 10)\n"
         "Fault injection (each fires once; N counts from 1 over the simulator's lifetime):\n"
         "  --reply-delay-ms N   delay every reply by N ms\n"
         "  --drop-after N       close the connection after replying to command N\n"
         "  --garbage-at N       answer command N with garbage instead of executing it\n"
         "  --alarm-on-move N    stop motion command N halfway with emergency stop 0061\n"
         "  --stall-at N         never answer command N\n"
         "  --random-faults P    each command draws a stall, garbage, drop or move alarm with\n"
         "                       probability P (0..1), for soak runs\n"
         "  --seed N             seed of the random faults (default 1)\n";
}

bool parseNumber(const std::string& s, double lo, double hi, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(s, &used);
    return used == s.size() && out >= lo && out <= hi;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  MelfaSimServerOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(std::cout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "melfa-sim: " << a << " needs a value (or is unknown).\n";
      usage(std::cerr);
      return 2;
    }
    const std::string v = argv[++i];
    double x = 0;
    auto number = [&](double lo, double hi) {
      if (parseNumber(v, lo, hi, x)) return true;
      std::cerr << "melfa-sim: " << a << " takes a number in " << lo << " .. " << hi << ", not \""
                << v << "\".\n";
      return false;
    };
    constexpr double kMaxCount = 1e9;
    if (a == "--bind") {
      o.bind_address = v;
    } else if (a == "--port") {
      if (!number(0, 65535)) return 2;
      o.port = static_cast<std::uint16_t>(x);
    } else if (a == "--time-scale") {
      if (!number(0.01, 1000)) return 2;
      o.sim.time_scale = x;
    } else if (a == "--override") {
      if (!number(1, 100)) return 2;
      o.sim.initial_override = static_cast<int>(x);
    } else if (a == "--reply-delay-ms") {
      if (!number(0, 600000)) return 2;
      o.sim.faults.reply_delay = std::chrono::milliseconds(static_cast<long>(x));
    } else if (a == "--drop-after") {
      if (!number(1, kMaxCount)) return 2;
      o.sim.faults.drop_after_commands = static_cast<int>(x);
    } else if (a == "--garbage-at") {
      if (!number(1, kMaxCount)) return 2;
      o.sim.faults.garbage_reply_at = static_cast<int>(x);
    } else if (a == "--alarm-on-move") {
      if (!number(1, kMaxCount)) return 2;
      o.sim.faults.alarm_on_move = static_cast<int>(x);
    } else if (a == "--stall-at") {
      if (!number(1, kMaxCount)) return 2;
      o.sim.faults.stall_at = static_cast<int>(x);
    } else if (a == "--random-faults") {
      if (!number(0, 1)) return 2;
      o.sim.faults.random_fault_probability = x;
    } else if (a == "--seed") {
      if (!number(0, 4294967295.0)) return 2;
      o.sim.faults.random_seed = static_cast<unsigned>(x);
    } else {
      std::cerr << "melfa-sim: unknown option " << a << ".\n";
      usage(std::cerr);
      return 2;
    }
  }

  // Block the stop signals before the server thread starts, so only sigwait sees them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  phenoarm::devices::MelfaSimServer server(o);
  if (auto s = server.start(); !s) {
    std::cerr << "melfa-sim: " << s.error().message << "\n";
    return 1;
  }
  std::cout << "melfa-sim: RV-3SD simulator listening on " << o.bind_address << ":" << server.port()
            << " (time scale " << o.sim.time_scale << ")" << std::endl;
  int sig = 0;
  sigwait(&stop_signals, &sig);
  server.stop();
  std::cout << "melfa-sim: stopped" << std::endl;
  return 0;
}
