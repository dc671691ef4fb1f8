// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/main_window.h"

#include <algorithm>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QListWidget>
#include <QLocale>
#include <QMenuBar>
#include <QProgressBar>
#include <QSignalBlocker>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QToolBar>

#include <vtkRenderer.h>

#include "core/session.h"
#include "ui/leaf_panel.h"
#include "ui/plant_queue_panel.h"
#include "ui/results_scene.h"
#include "ui/scan_workflow.h"
#include "ui/session_processor.h"
#include "ui/session_results.h"
#include "ui/session_scene.h"
#include "ui/station_controller.h"
#include "ui/trait_panel.h"
#include "ui/vtk_view.h"

namespace phenoarm::ui {
namespace {

struct ModeEntry {
  ColourMode mode;
  const char* label;
};
// In ColourMode's order: the combo box and the action group are indexed by the mode.
constexpr ModeEntry kModes[] = {
    {ColourMode::View, "Colour by view"},
    {ColourMode::Height, "Colour by height"},
    {ColourMode::TruthLabel, "Colour by truth label"},
    {ColourMode::Segmented, "Colour by segmentation"},
};

int indexOf(ColourMode mode) {
  return static_cast<int>(mode);
}

constexpr int kProgressSteps = 1000;
// Wide enough for the leaf table's seven columns at their content width.
constexpr int kTraitDockWidthPx = 560;

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      processor_(std::make_unique<SessionProcessor>()),
      station_(std::make_unique<StationController>()) {
  setWindowTitle(QStringLiteral("phenoarm"));
  view_ = new VtkView(this);
  setCentralWidget(view_);
  summary_label_ = new QLabel(tr("No session open"), this);
  progress_bar_ = new QProgressBar(this);
  progress_bar_->setRange(0, kProgressSteps);
  progress_bar_->setMaximumWidth(200);
  progress_bar_->hide();
  statusBar()->addPermanentWidget(progress_bar_);
  statusBar()->addPermanentWidget(summary_label_);

  sessions_list_ = new QListWidget(this);
  sessions_dock_ = new QDockWidget(tr("Sessions"), this);
  sessions_dock_->setObjectName(QStringLiteral("sessions_dock"));
  sessions_dock_->setWidget(sessions_list_);
  addDockWidget(Qt::LeftDockWidgetArea, sessions_dock_);
  sessions_dock_->hide();
  connect(sessions_list_, &QListWidget::currentItemChanged, this, [this](QListWidgetItem* item) {
    if (item) openSession(item->data(Qt::UserRole).toString());
  });
  buildTraitDock();
  buildStationDock();
  buildLeafDock();
  buildLogDock();

  connect(processor_.get(), &SessionProcessor::succeeded, this,
          [this](const QString& dir) { onProcessingEnded(dir, QString()); });
  connect(processor_.get(), &SessionProcessor::failed, this, &MainWindow::onProcessingEnded);

  buildMenusAndToolbar();
  wireStation();
  syncColourControls();
  syncStationActions();
  resize(1440, 900);
  resizeDocks({traits_dock_}, {kTraitDockWidthPx}, Qt::Horizontal);
}

MainWindow::~MainWindow() {
  // Stop the workers first: their last signals must not reach a half-destroyed window.
  workflow_.reset();
  station_.reset();
  processor_.reset();
  // The view's GL context must be current while the actors free their buffers.
  if (scene_) {
    view_->makeCurrent();
    scene_->removeFrom(view_->renderer());
    scene_.reset();
    view_->doneCurrent();
  }
}

void MainWindow::buildTraitDock() {
  trait_panel_ = new TraitPanel(this);
  traits_dock_ = new QDockWidget(tr("Traits"), this);
  traits_dock_->setObjectName(QStringLiteral("traits_dock"));
  traits_dock_->setWidget(trait_panel_);
  addDockWidget(Qt::RightDockWidgetArea, traits_dock_);
  connect(trait_panel_, &TraitPanel::leafSelected, this, &MainWindow::highlightLeaf);
}

void MainWindow::buildMenusAndToolbar() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open session..."), this, &MainWindow::chooseSession);
  open->setShortcut(QKeySequence::Open);
  file->addAction(tr("Open &folder of sessions..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open a folder of sessions"));
    if (!dir.isEmpty()) openSessionFolder(dir);
  });
  QAction* export_traits = file->addAction(tr("&Export traits..."), this, &MainWindow::exportTraits);
  export_traits->setObjectName(QStringLiteral("export_traits"));
  export_traits->setStatusTip(tr("Write the trait table of a batch, plant or date range to CSV."));
  QAction* history = file->addAction(tr("Growth &history and statistics..."), this, &MainWindow::showHistory);
  history->setObjectName(QStringLiteral("growth_history"));
  history->setStatusTip(tr("Plot each plant's traits over the days, the batch statistics and the infection "
                           "effect test; save the batch report."));
  file->addSeparator();
  QAction* calibrate = file->addAction(tr("&Calibrate sensor mounting..."), this, &MainWindow::calibrateMounting);
  calibrate->setObjectName(QStringLiteral("calibrate_mounting"));
  calibrate->setStatusTip(tr("Hand-eye calibration of the DSLR or the ToF camera on the flange, through the arm."));
  QAction* settings = file->addAction(tr("&Settings..."), this, &MainWindow::editSettings);
  settings->setObjectName(QStringLiteral("settings"));
  settings->setShortcut(QKeySequence::Preferences);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* view_menu = menuBar()->addMenu(tr("&View"));
  colour_actions_ = new QActionGroup(this);
  colour_combo_ = new QComboBox(this);
  for (const ModeEntry& entry : kModes) {
    QAction* action = view_menu->addAction(tr(entry.label));
    action->setCheckable(true);
    colour_actions_->addAction(action);
    connect(action, &QAction::triggered, this, [this, mode = entry.mode] { setColourMode(mode); });
    colour_combo_->addItem(tr(entry.label));
  }
  connect(colour_combo_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int index) { setColourMode(kModes[index].mode); });
  view_menu->addSeparator();
  QAction* reset = view_menu->addAction(tr("&Reset view"), this, &MainWindow::resetView);
  reset->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
  QAction* shot = view_menu->addAction(tr("Save &screenshot..."), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save the 3D view as"),
                                                      QStringLiteral("phenoarm-view.png"), tr("PNG images (*.png)"));
    if (!path.isEmpty() && saveScreenshot(path)) statusBar()->showMessage(tr("Saved %1").arg(path));
  });
  shot->setObjectName(QStringLiteral("save_screenshot"));
  view_menu->addSeparator();
  view_menu->addAction(sessions_dock_->toggleViewAction());
  view_menu->addAction(traits_dock_->toggleViewAction());
  view_menu->addAction(station_dock_->toggleViewAction());
  view_menu->addAction(log_dock_->toggleViewAction());

  QMenu* process_menu = menuBar()->addMenu(tr("&Process"));
  process_action_ = process_menu->addAction(tr("&Process 3D data"), this, &MainWindow::processSession);
  process_action_->setObjectName(QStringLiteral("process_3d"));
  process_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_P));
  process_action_->setStatusTip(
      tr("Segment the session's merged cloud and measure its traits; rewrites results/ (raw data is kept)."));
  buildStationActions(process_menu);

  QToolBar* bar = addToolBar(tr("View"));
  bar->setObjectName(QStringLiteral("view_toolbar"));
  bar->addAction(open);
  bar->addWidget(colour_combo_);
  bar->addAction(reset);
  bar->addSeparator();
  bar->addAction(scan_action_);
  bar->addAction(acquire_action_);
  bar->addAction(process_action_);
  bar->addAction(compute_action_);
  bar->addSeparator();
  bar->addAction(stop_action_);
  // Stop must be found at a glance.
  bar->widgetForAction(stop_action_)->setStyleSheet(
      QStringLiteral("QToolButton { background: #c62828; color: white; font-weight: bold; "
                     "padding: 2px 10px; border-radius: 3px; }"));
}

void MainWindow::chooseSession() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open session folder"));
  if (dir.isEmpty() || !openSession(dir)) return;
  addToSessionList(dir);
}

void MainWindow::addToSessionList(const QString& dir) {
  for (int row = 0; row < sessions_list_->count(); ++row) {
    if (sessions_list_->item(row)->data(Qt::UserRole).toString() == dir) return;
  }
  auto* item = new QListWidgetItem(QFileInfo(dir).fileName());
  item->setData(Qt::UserRole, dir);
  item->setToolTip(dir);
  const QSignalBlocker block(sessions_list_);
  sessions_list_->addItem(item);
  sessions_list_->setCurrentItem(item);
  sessions_dock_->show();
}

bool MainWindow::openSession(const QString& dir) {
  auto loaded = core::loadSession(std::filesystem::path(dir.toStdString()));
  if (!loaded) {
    showError(tr("Could not open session %1: %2")
                  .arg(dir, QString::fromStdString(loaded.error().message)));
    return false;
  }
  auto scene = std::make_unique<SessionScene>(buildSceneCloud(loaded.value()));
  view_->makeCurrent();
  if (scene_) scene_->removeFrom(view_->renderer());
  scene_ = std::move(scene);
  view_->doneCurrent();
  scene_->addTo(view_->renderer());
  session_dir_ = dir;
  plant_id_ = QString::fromStdString(loaded->manifest.plant.id);
  last_error_.clear();
  const QString results_problem = loadResults();

  // A processed session opens on its results; otherwise the raw mode chosen last, if any.
  if (colourModeAvailable(ColourMode::Segmented)) {
    mode_ = ColourMode::Segmented;
  } else if (!colourModeAvailable(mode_) || mode_ == ColourMode::Segmented) {
    mode_ = ColourMode::Height;
  }
  scene_->setColourMode(mode_);
  syncColourControls();
  syncStationActions();
  summary_label_->setText(summary());
  if (!results_problem.isEmpty()) {
    showError(results_problem);
  } else {
    const QString note = QString::fromStdString(scene_->cloud().note);
    statusBar()->showMessage(note.isEmpty() ? tr("Opened %1").arg(dir) : note);
  }
  resetView();
  emit sessionOpened(dir);
  return true;
}

QString MainWindow::loadResults() {
  QString problem;
  std::unique_ptr<ResultsScene> results_scene;
  auto results = loadSessionResults(std::filesystem::path(session_dir_.toStdString()));
  if (!results) {
    problem = tr("Could not read the results of %1: %2")
                  .arg(session_dir_, QString::fromStdString(results.error().message));
    segmented_note_ = problem;
    trait_panel_->showMessage(problem);
    leaf_panel_->setSession(session_dir_, nullptr);
  } else if (!results->has_value()) {
    segmented_note_ = tr("Not processed yet: use Process 3D data.");
    trait_panel_->showMessage(segmented_note_);
    leaf_panel_->setSession(session_dir_, nullptr);
  } else {
    const SessionResults& shown = **results;
    trait_panel_->setTraits(shown.traits);
    leaf_panel_->setSession(session_dir_, &shown.traits);
    if (shown.hasSegmented()) {
      results_scene = std::make_unique<ResultsScene>(shown.segmented, shown.traits.traits);
      segmented_note_.clear();
    } else {
      segmented_note_ = QString::fromStdString(shown.segmented_note);
      problem = segmented_note_;
    }
  }
  view_->makeCurrent();
  scene_->setResults(std::move(results_scene));
  view_->doneCurrent();
  return problem;
}

void MainWindow::setSessionList(const QStringList& dirs) {
  const QSignalBlocker block(sessions_list_);
  sessions_list_->clear();
  for (const QString& dir : dirs) {
    auto* item = new QListWidgetItem(QFileInfo(dir).fileName());
    item->setData(Qt::UserRole, dir);
    item->setToolTip(QDir(dir).absolutePath());
    sessions_list_->addItem(item);
  }
  if (!dirs.isEmpty()) sessions_list_->setCurrentRow(0);
  sessions_dock_->setVisible(!dirs.isEmpty());
}

bool MainWindow::colourModeAvailable(ColourMode mode) const {
  switch (mode) {
    case ColourMode::TruthLabel:
      return scene_ && scene_->cloud().hasTruthLabels();
    case ColourMode::Segmented:
      return scene_ && scene_->results() != nullptr;
    default:
      return true;
  }
}

bool MainWindow::setColourMode(ColourMode mode) {
  if (!colourModeAvailable(mode)) {
    syncColourControls();
    return false;
  }
  mode_ = mode;
  if (scene_) scene_->setColourMode(mode);
  syncColourControls();
  view_->update();
  return true;
}

bool MainWindow::processing() const {
  return processor_->busy();
}

void MainWindow::processSession() {
  // Through the workflow, so the parameters are recorded once the pipeline has run.
  if (session_dir_.isEmpty() || !workflow_->processSession(session_dir_)) return;
  statusBar()->showMessage(tr("Processing %1...").arg(session_dir_));
  syncStationActions();
}

void MainWindow::onProcessingEnded(const QString& dir, const QString& error) {
  syncStationActions();
  if (dir == scanned_unopened_) {
    // Scan plant: the new session is shown once, with its results (or raw, with the error).
    scanned_unopened_.clear();
    if (openSession(dir)) addToSessionList(dir);
    if (!error.isEmpty()) showError(tr("Processing %1 failed: %2").arg(dir, error));
    emit processingFinished(dir, error);
    return;
  }
  if (!error.isEmpty()) {
    showError(tr("Processing %1 failed: %2").arg(dir, error));
  } else if (dir == session_dir_ && scene_) {
    const int highlighted = trait_panel_->selectedLeaf();
    const QString problem = loadResults();
    if (colourModeAvailable(ColourMode::Segmented)) setColourMode(ColourMode::Segmented);
    syncColourControls();
    if (highlighted > 0) trait_panel_->selectLeaf(highlighted);
    view_->update();
    if (!problem.isEmpty()) {
      showError(problem);
    } else {
      last_error_.clear();
      statusBar()->showMessage(tr("Processed %1").arg(dir));
    }
  } else {
    statusBar()->showMessage(tr("Processed %1").arg(dir));
  }
  emit processingFinished(dir, error);
}

void MainWindow::highlightLeaf(int leaf_index) {
  if (!scene_) return;
  scene_->setHighlightedLeaf(leaf_index);
  // Highlighting is drawn on the segmented cloud, so a selection brings it up.
  if (leaf_index > 0 && mode_ != ColourMode::Segmented) setColourMode(ColourMode::Segmented);
  view_->update();
}

QString MainWindow::summary() const {
  if (!scene_) return tr("No session open");
  return tr("Plant %1 | %2 views | %3 points")
      .arg(plant_id_.isEmpty() ? tr("(no id)") : plant_id_)
      .arg(scene_->cloud().T_base_tof.size())
      .arg(QLocale().toString(static_cast<qulonglong>(scene_->pointCount())));
}

bool MainWindow::saveScreenshot(const QString& path) {
  const QImage frame = view_->grabFrame();
  if (!frame.isNull() && frame.save(path, "PNG")) return true;
  showError(tr("Could not save the screenshot to %1: choose a folder you can write to.").arg(path));
  return false;
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (!shown_) resetView();
  shown_ = true;
}

void MainWindow::resetView() {
  if (scene_) {
    scene_->aimCamera(view_->renderer(), static_cast<double>(view_->width()) / std::max(1, view_->height()));
    view_->update();
  } else {
    view_->resetCamera();
  }
}

void MainWindow::syncColourControls() {
  const QString no_session = tr("No session open");
  const QString truth_note = scene_ ? QString::fromStdString(scene_->cloud().note) : no_session;
  const QString segmented_note = scene_ ? segmented_note_ : no_session;
  const QSignalBlocker block(colour_combo_);
  const QList<QAction*> actions = colour_actions_->actions();
  auto* model = qobject_cast<QStandardItemModel*>(colour_combo_->model());
  for (const auto& [mode, why] : {std::pair{ColourMode::TruthLabel, truth_note},
                                  std::pair{ColourMode::Segmented, segmented_note}}) {
    const bool available = colourModeAvailable(mode);
    if (model) {
      QStandardItem* item = model->item(indexOf(mode));
      item->setEnabled(available);
      item->setToolTip(available ? QString() : why);
    }
    actions[indexOf(mode)]->setEnabled(available);
    actions[indexOf(mode)]->setToolTip(available ? QString() : why);
  }
  colour_combo_->setCurrentIndex(indexOf(mode_));
  actions[indexOf(mode_)]->setChecked(true);
}

void MainWindow::showError(const QString& message) {
  last_error_ = message;
  statusBar()->showMessage(message);
  appendLog(message);
  qWarning("%s", qPrintable(message));
}

}  // namespace phenoarm::ui
