// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/result.h"
#include "core/types.h"
#include "devices/arm/melfa_controller_sim.h"

/// The simulated controller on TCP: what melfa-sim runs and the client tests start in-process.
namespace phenoarm::devices {

/// Where the simulator listens, and how it behaves.
struct MelfaSimServerOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 10001;  ///< the first R-protocol port; 0 picks a free one (tests)
  MelfaSimOptions sim;
};

/// A Boost.Asio TCP server around one MelfaControllerSim, on its own thread. Requests are
/// CR-terminated lines; each connection is served one request at a time, replies are sent
/// when the simulator says (reply delay, EXEC2 completion). Several connections share the one
/// controller state, as they would share the arm.
class MelfaSimServer {
 public:
  explicit MelfaSimServer(MelfaSimServerOptions options);
  ~MelfaSimServer();  ///< stops the thread and closes all connections
  MelfaSimServer(const MelfaSimServer&) = delete;
  MelfaSimServer& operator=(const MelfaSimServer&) = delete;

  /// Binds and starts serving on a background thread. Fails with Io when the address cannot
  /// be bound (the message names it and suggests another port), or InvalidInput for a
  /// malformed address. Call once.
  core::Status start();
  /// Stops serving; safe to call twice.
  void stop();
  /// The bound port (the chosen one when options.port was 0); 0 before start().
  std::uint16_t port() const;

  /// T_base_flange the simulated arm really has now (thread-safe), metres.
  core::Pose pose() const;
  /// Joint angles the simulated arm really has now (thread-safe), radians.
  JointVector joints() const;
  /// The controller flags now (thread-safe).
  MelfaControllerSim::Snapshot snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phenoarm::devices
