// SPDX-License-Identifier: GPL-3.0-or-later
// The station half of MainWindow: the connection panel, the plant queue, the scan actions,
// Stop and the log, wired to the StationController and the ScanWorkflow.
#include <utility>

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QListWidget>
#include <QMenu>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QSettings>
#include <QStatusBar>
#include <QToolButton>
#include <QVBoxLayout>

#include "calibration/calibration_store.h"
#include "core/trait_store.h"
#include "ui/connection_panel.h"
#include "ui/leaf_panel.h"
#include "ui/main_window.h"
#include "ui/plant_queue_model.h"
#include "ui/plant_queue_panel.h"
#include "ui/scan_workflow.h"
#include "ui/session_processor.h"
#include "ui/station_controller.h"
#include "ui/settings_dialog.h"
#include "ui/calibration_wizard.h"
#include "ui/history_dialog.h"
#include "ui/trait_export_dialog.h"
#include "ui/trait_panel.h"

namespace phenoarm::ui {
namespace {

// Enough lines for a day of scans; older ones scroll out so the panel stays fast.
constexpr int kLogLines = 5000;
// Room for the queue's id, batch, treatment and status columns; a few log lines.
constexpr int kStationDockWidthPx = 360;
constexpr int kLogDockHeightPx = 110;

}  // namespace

void MainWindow::buildStationDock() {
  connection_panel_ = new ConnectionPanel(this);
  queue_panel_ = new PlantQueuePanel(this);
  auto* box = new QWidget(this);
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(connection_panel_);
  layout->addWidget(queue_panel_, 1);
  station_dock_ = new QDockWidget(tr("Station"), this);
  station_dock_->setObjectName(QStringLiteral("station_dock"));
  station_dock_->setWidget(box);
  addDockWidget(Qt::LeftDockWidgetArea, station_dock_);
  splitDockWidget(station_dock_, sessions_dock_, Qt::Vertical);  // the day's sessions below

  workflow_ = std::make_unique<ScanWorkflow>(*station_, *processor_, *queue_panel_->model());
  applySettings(StationSettings{});
}

void MainWindow::buildLogDock() {
  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(kLogLines);
  log_dock_ = new QDockWidget(tr("Log"), this);
  log_dock_->setObjectName(QStringLiteral("log_dock"));
  log_dock_->setWidget(log_);
  addDockWidget(Qt::BottomDockWidgetArea, log_dock_);
  resizeDocks({station_dock_}, {kStationDockWidthPx}, Qt::Horizontal);
  resizeDocks({log_dock_}, {kLogDockHeightPx}, Qt::Vertical);
}

void MainWindow::buildStationActions(QMenu* menu) {
  scan_action_ = menu->addAction(tr("&Scan plant"), this, [this] {
    if (workflow_->scanPlant()) syncStationActions();
  });
  scan_action_->setObjectName(QStringLiteral("scan_plant"));
  scan_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  scan_action_->setStatusTip(tr("Acquire, process and compute the parameters of the current plant."));
  acquire_action_ = menu->addAction(tr("&Acquire 3D data"), this, [this] {
    if (workflow_->acquirePlant()) syncStationActions();
  });
  acquire_action_->setObjectName(QStringLiteral("acquire_3d"));
  acquire_action_->setStatusTip(tr("Move the arm through the views and record a session of the current plant."));
  menu->addAction(process_action_);  // keeps the thesis's order in the menu
  compute_action_ = menu->addAction(tr("&Compute parameters"), this, &MainWindow::computeParameters);
  compute_action_->setObjectName(QStringLiteral("compute_parameters"));
  compute_action_->setStatusTip(tr("Record the shown session's traits in the trait database."));
  reprocess_all_action_ = menu->addAction(tr("&Reprocess listed sessions"), this, [this] {
    if (workflow_->processSessions(sessionList())) syncStationActions();
  });
  reprocess_all_action_->setObjectName(QStringLiteral("reprocess_all"));
  reprocess_all_action_->setStatusTip(
      tr("Run the pipeline again on every session in the Sessions list and record their traits."));
  menu->addSeparator();
  cancel_action_ = menu->addAction(tr("Cancel"), this, [this] { workflow_->cancel(); });
  cancel_action_->setObjectName(QStringLiteral("cancel_run"));
  cancel_action_->setStatusTip(tr("Stop the running step; recorded views are kept, no session is made."));
  stop_action_ = menu->addAction(tr("STOP arm"), this, &MainWindow::stopStation);
  stop_action_->setObjectName(QStringLiteral("stop_arm"));
  stop_action_->setShortcut(QKeySequence(Qt::Key_Escape));
  stop_action_->setStatusTip(tr("Stop the arm's motion and turn its servo off (Esc)."));
  stop_action_->setShortcutContext(Qt::ApplicationShortcut);
  // Never disabled: Stop must be reachable whatever runs.
  cancel_button_ = new QToolButton(this);
  cancel_button_->setDefaultAction(cancel_action_);
  cancel_button_->hide();
  statusBar()->addPermanentWidget(cancel_button_);
}

void MainWindow::wireStation() {
  const StationWorker* worker = station_->worker();
  connect(connection_panel_, &ConnectionPanel::connectRequested, this,
          [this](const QString& host, quint16 port) {
            for (Device d : {Device::Arm, Device::Tof, Device::Dslr})
              connection_panel_->setDeviceState(d, DeviceState::Connecting);
            station_->connectArm(host, port, settings_.speed_override_percent);
          });
  connect(connection_panel_, &ConnectionPanel::disconnectRequested, this,
          [this] { station_->disconnectArm(); });
  connect(connection_panel_, &ConnectionPanel::readinessChanged, this, [this] { syncStationActions(); });
  connect(queue_panel_, &PlantQueuePanel::currentPlantChanged, this, [this] { syncStationActions(); });
  connect(worker, &StationWorker::armConnected, this, [this](const QString& robot) {
    connection_panel_->setDeviceState(Device::Arm, DeviceState::Ready, robot);
    // The simulated and replayed cameras need no link of their own: ready with the arm.
    connection_panel_->setDeviceState(Device::Tof, DeviceState::Ready,
                                      settings_.tof_backend == kBackendReplay
                                          ? tr("replay of %1").arg(settings_.tof_replay_session)
                                          : tr("simulated SR4000"));
    // The DSLR is opened for each leaf image (Leaf dock), so here it is only named.
    connection_panel_->setDeviceState(Device::Dslr, DeviceState::Ready,
                                      tr("%1 (Leaf dock: Take color image)").arg(settings_.dslr_backend));
  });
  connect(worker, &StationWorker::armFailed, this, [this](const QString& message) {
    connection_panel_->setDeviceState(Device::Arm, DeviceState::Error, message);
    connection_panel_->setDeviceState(Device::Tof, DeviceState::Disconnected);
    connection_panel_->setDeviceState(Device::Dslr, DeviceState::Disconnected);
    showError(tr("Arm: %1").arg(message));
  });
  connect(worker, &StationWorker::armDisconnected, this, [this] {
    for (Device d : {Device::Arm, Device::Tof, Device::Dslr})
      connection_panel_->setDeviceState(d, DeviceState::Disconnected);
  });
  connect(worker, &StationWorker::armStopped, this, [this](const QString& error) {
    if (error.isEmpty()) statusBar()->showMessage(tr("Arm stopped, servo off."));
    else showError(tr("Stop failed: %1. Use the teach pendant's emergency stop.").arg(error));
  });
  connect(worker, &StationWorker::logged, this, &MainWindow::appendLog);

  connect(workflow_.get(), &ScanWorkflow::logged, this, &MainWindow::appendLog);
  connect(workflow_.get(), &ScanWorkflow::progressed, this, [this](double fraction, const QString& stage) {
    progress_bar_->setValue(static_cast<int>(fraction * progress_bar_->maximum()));
    progress_bar_->show();
    cancel_button_->show();
    statusBar()->showMessage(stage);
  });
  connect(workflow_.get(), &ScanWorkflow::sessionAcquired, this, [this](const QString& dir, bool processing_follows) {
    if (processing_follows) {
      scanned_unopened_ = dir;  // opened once processed: the work of drawing it twice is saved
    } else if (openSession(dir)) {
      addToSessionList(dir);
    }
  });
  connect(workflow_.get(), &ScanWorkflow::parametersComputed, this, [this](const QString& dir) {
    if (dir == session_dir_) traits_dock_->show();
  });
  connect(workflow_.get(), &ScanWorkflow::finished, this, &MainWindow::onWorkflowFinished);
}

void MainWindow::onWorkflowFinished(const QString& error) {
  // Processing never started (or never ended): show what was recorded.
  if (!scanned_unopened_.isEmpty()) {
    const QString dir = std::exchange(scanned_unopened_, QString());
    if (openSession(dir)) addToSessionList(dir);
  }
  progress_bar_->hide();
  cancel_button_->hide();
  queue_panel_->setLocked(false);
  const bool connected = connection_panel_->isConnected();
  for (Device d : {Device::Arm, Device::Tof})
    if (connected && connection_panel_->deviceState(d) == DeviceState::Busy)
      connection_panel_->setDeviceState(d, DeviceState::Ready);
  if (!error.isEmpty()) showError(error);
  syncStationActions();
}

void MainWindow::computeParameters() {
  if (!session_dir_.isEmpty()) workflow_->computeParameters(session_dir_);
}

void MainWindow::exportTraits() {
  TraitExportDialog dialog(workflow_->databasePath(), this);
  if (dialog.exec() == QDialog::Accepted) statusBar()->showMessage(dialog.outcome());
}

void MainWindow::showHistory() {
  // Modeless: the technician keeps scanning while looking at the plots.
  auto* dialog = new HistoryDialog(workflow_->databasePath(), this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->show();
}

bool MainWindow::applySettings(const StationSettings& settings) {
  settings_ = settings;
  if (!connection_panel_->isConnected()) {
    connection_panel_->setHost(settings.arm_host);
    connection_panel_->setPort(static_cast<quint16>(settings.arm_port));
  }
  setSessionsRoot(effectiveSessionsFolder(settings));
  setDatabasePath(effectiveTraitDatabase(settings));
  ScanRequest scan;
  scan.arc = viewArc(settings);
  scan.settle_ms = settings.settle_ms;
  if (settings.tof_backend == kBackendReplay) scan.tof_replay_session = settings.tof_replay_session;
  bool ok = true;
  if (!settings.calibration_file.trimmed().isEmpty()) {
    auto calibration = calibrationInForce(settings);
    if (calibration) {
      scan.calibration = calib::toSessionCalibration(*calibration, settings.calibration_file.toStdString());
    } else {
      showError(tr("The calibration file cannot be used, scans keep the thesis's mounting: %1")
                    .arg(QString::fromStdString(calibration.error().message)));
      ok = false;
    }
  }
  workflow_->setScanOptions(scan);
  workflow_->setPipelineParams(settings.pipeline);
  return ok;
}

void MainWindow::editSettings() {
  SettingsDialog dialog(settings_, !session_dir_.isEmpty(), this);
  if (dialog.exec() != QDialog::Accepted) return;
  QSettings store;
  saveStationSettings(store, dialog.settings());
  applySettings(dialog.settings());
  appendLog(tr("Settings saved to %1").arg(store.fileName()));
  if (dialog.reprocessRequested()) processSession();
}

void MainWindow::calibrateMounting() {
  // The wizard holds its own controller connection; the controller grants one at a time.
  if (connection_panel_->isConnected()) {
    showError(tr("Disconnect the station first: the calibration wizard connects to the controller itself."));
    return;
  }
  const auto path = CalibrationWizard::calibrate(this, settings_);
  if (!path) return;
  StationSettings changed = settings_;
  changed.calibration_file = *path;
  QSettings store;
  saveStationSettings(store, changed);
  applySettings(changed);
  appendLog(tr("Calibration %1 written and put in force").arg(*path));
}

bool MainWindow::leafBusy() const {
  return station_->leafBusy() || diagnosing_;
}

void MainWindow::stopStation() {
  station_->stop();
  workflow_->cancel();
  appendLog(tr("Stop pressed: stopping the arm, servo off"));
}

void MainWindow::syncStationActions() {
  if (!workflow_) return;
  const bool busy = workflow_->busy() || leafBusy();
  const bool ready = connection_panel_->allReady() && queue_panel_->currentRow() >= 0;
  leaf_panel_->setStationState(connection_panel_->allReady(), busy);
  scan_action_->setEnabled(!busy && ready);
  acquire_action_->setEnabled(!busy && ready);
  process_action_->setEnabled(!busy && !session_dir_.isEmpty());
  compute_action_->setEnabled(!busy && !session_dir_.isEmpty());
  reprocess_all_action_->setEnabled(!busy && sessions_list_->count() > 0);
  cancel_action_->setEnabled(busy);
  if (busy) {
    queue_panel_->setLocked(true);
    for (Device d : {Device::Arm, Device::Tof})
      if (workflow_->step() == ScanWorkflow::Step::Acquiring)
        connection_panel_->setDeviceState(d, DeviceState::Busy, tr("scanning"));
  }
}

bool MainWindow::openSessionFolder(const QString& folder) {
  QStringList dirs;
  const QDir root(folder);
  for (const QString& name : root.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name))
    if (QFileInfo::exists(root.filePath(name + QStringLiteral("/session.json")))) dirs << root.filePath(name);
  if (dirs.isEmpty()) {
    showError(tr("No session in %1: a session is a folder with a session.json.").arg(folder));
    return false;
  }
  setSessionList(dirs);
  appendLog(tr("%1 sessions in %2").arg(dirs.size()).arg(folder));
  openSession(dirs.first());
  syncStationActions();
  return true;
}

QStringList MainWindow::sessionList() const {
  QStringList dirs;
  for (int row = 0; row < sessions_list_->count(); ++row)
    dirs << sessions_list_->item(row)->data(Qt::UserRole).toString();
  return dirs;
}

void MainWindow::appendLog(const QString& line) {
  if (log_) log_->appendPlainText(QDateTime::currentDateTime().toString(QStringLiteral("hh:mm:ss ")) + line);
}

QString MainWindow::logText() const {
  return log_->toPlainText();
}

void MainWindow::setSessionsRoot(const QString& dir) {
  workflow_->setSessionsRoot(dir);
}

void MainWindow::setDatabasePath(const QString& path) {
  workflow_->setDatabasePath(path);
}

void MainWindow::setSettleMs(int ms) {
  workflow_->setSettleMs(ms);
}

}  // namespace phenoarm::ui
