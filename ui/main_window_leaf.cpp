// SPDX-License-Identifier: GPL-3.0-or-later
// The leaf half of MainWindow: the Leaf dock (leaf selector, Acquire, Take color image,
// Diagnose, Gripping, the leaf image and the diagnosis), wired to the station worker and to a
// background diagnosis run.
#include <filesystem>

#include <QDockWidget>
#include <QFile>
#include <QFutureWatcher>
#include <QProgressBar>
#include <QStatusBar>
#include <QToolButton>
#include <QtConcurrent/QtConcurrentRun>

#include "calibration/calibration_store.h"
#include "core/diagnosis_model_json.h"
#include "core/session_diagnosis.h"
#include "core/traits_io.h"
#include "ui/connection_panel.h"
#include "ui/leaf_panel.h"
#include "ui/main_window.h"
#include "ui/scan_workflow.h"
#include "ui/session_scene.h"
#include "ui/station_controller.h"
#include "ui/trait_panel.h"
#include "ui/vtk_view.h"

namespace phenoarm::ui {

namespace {

/// The model written into the program (resources/diagnosis/sim_leaf_model.json).
core::Result<core::DiagnosisModel> builtInModel() {
  QFile file(QStringLiteral(":/phenoarm/diagnosis/sim_leaf_model.json"));
  if (!file.open(QIODevice::ReadOnly))
    return core::makeError(core::ErrorCode::NotFound, "The built-in diagnosis model is missing from this build.");
  return core::diagnosisModelFromJson(file.readAll().toStdString(), "the built-in diagnosis model");
}

}  // namespace

core::Result<core::DiagnosisModel> MainWindow::diagnosisModel() const {
  if (settings_.diagnosis_model.trimmed().isEmpty()) return builtInModel();
  return core::loadDiagnosisModel(settings_.diagnosis_model.toStdString());
}

void MainWindow::buildLeafDock() {
  leaf_panel_ = new LeafPanel(this);
  leaf_dock_ = new QDockWidget(tr("Leaf"), this);
  leaf_dock_->setObjectName(QStringLiteral("leaf_dock"));
  leaf_dock_->setWidget(leaf_panel_);
  addDockWidget(Qt::RightDockWidgetArea, leaf_dock_);
  splitDockWidget(traits_dock_, leaf_dock_, Qt::Vertical);  // the leaf's work under its traits

  // The selector and the trait table choose the same leaf.
  connect(leaf_panel_, &LeafPanel::leafChosen, this, [this](int leaf) { trait_panel_->selectLeaf(leaf); });
  connect(trait_panel_, &TraitPanel::leafSelected, this, [this](int leaf) {
    if (leaf > 0) leaf_panel_->selectLeaf(leaf);
  });
  connect(leaf_panel_, &LeafPanel::actionRequested, this, &MainWindow::startLeafAction);
  connect(leaf_panel_, &LeafPanel::diagnoseRequested, this, &MainWindow::diagnoseSession);
  connect(station_->worker(), &StationWorker::leafWorkFinished, this, &MainWindow::onLeafWorkFinished);
  connect(station_->worker(), &StationWorker::progressed, this,
          [this](const QString& what, double fraction, const QString& stage) {
            if (!station_->leafBusy()) return;  // a scan's progress comes through the workflow
            progress_bar_->setValue(static_cast<int>(fraction * progress_bar_->maximum()));
            progress_bar_->show();
            statusBar()->showMessage(tr("%1: %2").arg(what, stage));
          });
}

void MainWindow::startLeafAction(LeafAction action) {
  if (session_dir_.isEmpty()) return;
  LeafRequest r;
  r.session_dir = session_dir_;
  r.leaf_index = leaf_panel_->selectedLeaf();
  r.settle_ms = settings_.settle_ms;
  r.dslr_backend = settings_.dslr_backend;
  r.replay_folder = settings_.dslr_replay_folder;
  if (!settings_.calibration_file.trimmed().isEmpty()) {
    auto calibration = calibrationInForce(settings_);
    if (!calibration) {
      leaf_panel_->showNote(tr("The calibration file cannot be used: %1")
                                .arg(QString::fromStdString(calibration.error().message)));
      return;
    }
    r.T_flange_dslr = calibration->dslr.T_flange_sensor;
    if (!calibration->gripper.T_flange_sensor.isApprox(core::Pose::Identity(), 1e-12))
      r.T_flange_gripper = calibration->gripper.T_flange_sensor;
  }
  if (workflow_->busy() || !station_->leafWork(action, r)) {
    leaf_panel_->showNote(tr("The station is busy: wait for the running step to end."));
    return;
  }
  trait_panel_->selectLeaf(r.leaf_index);  // its row, and the leaf highlighted in the 3D view
  static const char* const kWhat[] = {"Locating the target of leaf %1...", "Imaging leaf %1...",
                                      "Probing leaf %1..."};
  leaf_panel_->showNote(tr(kWhat[static_cast<int>(action)]).arg(r.leaf_index));
  if (action != LeafAction::Locate)
    connection_panel_->setDeviceState(Device::Arm, DeviceState::Busy, tr("leaf %1").arg(r.leaf_index));
  cancel_button_->show();
  syncStationActions();
}

void MainWindow::onLeafWorkFinished(const LeafOutcome& o) {
  progress_bar_->hide();
  cancel_button_->hide();
  if (connection_panel_->isConnected() && connection_panel_->deviceState(Device::Arm) == DeviceState::Busy)
    connection_panel_->setDeviceState(Device::Arm, DeviceState::Ready);
  leaf_panel_->showOutcome(o);
  if (o.session_dir == session_dir_ && scene_) {
    view_->makeCurrent();
    scene_->setLeafTarget(o.T_base_leaf, o.T_base_tool, o.action != LeafAction::Probe);
    view_->doneCurrent();
    view_->update();
  }
  if (!o.error.isEmpty()) showError(o.error);
  else statusBar()->showMessage(o.summary);
  syncStationActions();
}

void MainWindow::diagnoseSession() {
  if (session_dir_.isEmpty() || diagnosing_) return;
  auto model = diagnosisModel();
  if (!model) {
    showError(tr("Diagnosis model: %1 (Settings > Devices > Diagnosis model)")
                  .arg(QString::fromStdString(model.error().message)));
    return;
  }
  diagnosing_ = true;
  leaf_panel_->showNote(tr("Diagnosing the leaf images..."));
  syncStationActions();
  const QString dir = session_dir_;
  auto* watcher = new QFutureWatcher<core::Result<core::SessionDiagnosis>>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, dir] {
    watcher->deleteLater();
    diagnosing_ = false;
    const auto result = watcher->result();
    if (!result) {
      leaf_panel_->showNote(QString());
      showError(tr("Diagnosis of %1 failed: %2").arg(dir, QString::fromStdString(result.error().message)));
    } else if (dir == session_dir_) {
      // Only the diagnosis block changed: the 3D results and the table stay as they are.
      if (auto traits = core::readTraits(std::filesystem::path(dir.toStdString())); traits)
        leaf_panel_->showDiagnosis(traits->diagnosis);
      else
        showError(QString::fromStdString(traits.error().message));
      leaf_panel_->showNote(tr("Diagnosed %1 leaf images.").arg(result->leaves_diagnosed));
      appendLog(tr("diagnosis %1: %2").arg(dir, QString::fromStdString(result->call)));
    }
    syncStationActions();
  });
  // The model is moved into the job: the texture of a few images takes a moment.
  watcher->setFuture(QtConcurrent::run([dir, m = std::move(*model)] {
    return core::diagnoseSession(std::filesystem::path(dir.toStdString()), m);
  }));
}

}  // namespace phenoarm::ui
