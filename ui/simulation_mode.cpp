// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/simulation_mode.h"

#include <QPushButton>

#include "devices/arm/melfa_sim_server.h"
#include "ui/connection_panel.h"
#include "ui/main_window.h"
#include "ui/plant_queue_panel.h"

namespace phenoarm::ui {

SimulationMode::SimulationMode() = default;
SimulationMode::~SimulationMode() = default;

core::Result<std::unique_ptr<SimulationMode>> SimulationMode::start(MainWindow& window, double time_scale) {
  std::unique_ptr<SimulationMode> mode(new SimulationMode());
  devices::MelfaSimServerOptions options;
  options.port = 0;  // a free one: a real melfa-sim or controller may hold 10001
  options.sim.time_scale = time_scale;
  mode->server_ = std::make_unique<devices::MelfaSimServer>(options);
  if (auto s = mode->server_->start(); !s) return s.error();
  const QString problem = window.queuePanel()->importCsvFile(QString::fromLatin1(kDemoQueueResource));
  if (!problem.isEmpty()) return core::makeError(core::ErrorCode::Io, problem.toStdString());
  ConnectionPanel* panel = window.connectionPanel();
  panel->setHost(QStringLiteral("127.0.0.1"));
  panel->setPort(mode->port());
  panel->connectButton()->click();
  return mode;
}

quint16 SimulationMode::port() const {
  return server_->port();
}

}  // namespace phenoarm::ui
