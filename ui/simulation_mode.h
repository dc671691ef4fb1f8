// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>

#include <QString>

#include "core/result.h"

namespace phenoarm::devices {
class MelfaSimServer;
}

namespace phenoarm::ui {

class MainWindow;

/// The no-hardware mode a newcomer starts with: the controller simulator (the server
/// melfa-sim runs, speaking the real R-protocol over TCP) on a free loopback port, the demo
/// plant queue (resources/demo_queue.csv), and Connect pressed, so the whole workflow runs
/// with simulated arm, ToF camera and DSLR. Lives on the GUI thread; the simulator serves
/// from its own thread until this object is destroyed, which should be after the window
/// (whose arm then still reaches it to turn the servo off).
class SimulationMode {
 public:
  ~SimulationMode();
  SimulationMode(const SimulationMode&) = delete;
  SimulationMode& operator=(const SimulationMode&) = delete;

  /// Starts the simulator with motion `time_scale` times faster than the real arm (1 for
  /// the demo, more for tests), loads the demo queue into `window` and connects. Fails with
  /// the simulator's error (Io when no loopback port can be bound) or the queue's.
  static core::Result<std::unique_ptr<SimulationMode>> start(MainWindow& window, double time_scale = 1.0);

  /// The loopback port the simulator listens on.
  quint16 port() const;
  /// The simulated controller (its true arm state, for tests and the log).
  const devices::MelfaSimServer& server() const { return *server_; }

 private:
  SimulationMode();
  std::unique_ptr<devices::MelfaSimServer> server_;
};

/// The demo queue's resource path (three plants of batch "demo").
inline const char* kDemoQueueResource = ":/phenoarm/demo_queue.csv";

}  // namespace phenoarm::ui
