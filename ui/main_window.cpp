// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/main_window.h"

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
#include <QSignalBlocker>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QToolBar>

#include <vtkRenderer.h>

#include "core/session.h"
#include "ui/session_scene.h"
#include "ui/vtk_view.h"

namespace phenoarm::ui {
namespace {

struct ModeEntry {
  ColourMode mode;
  const char* label;
};
constexpr ModeEntry kModes[] = {
    {ColourMode::View, "Colour by view"},
    {ColourMode::Height, "Colour by height"},
    {ColourMode::TruthLabel, "Colour by truth label"},
};

int indexOf(ColourMode mode) {
  return static_cast<int>(mode);
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("phenoarm"));
  view_ = new VtkView(this);
  setCentralWidget(view_);
  summary_label_ = new QLabel(tr("No session open"), this);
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

  buildMenusAndToolbar();
  syncColourControls();
  resize(1100, 750);
}

MainWindow::~MainWindow() {
  // The view's GL context must be current while the actors free their buffers.
  if (scene_) {
    view_->makeCurrent();
    scene_->removeFrom(view_->renderer());
    scene_.reset();
    view_->doneCurrent();
  }
}

void MainWindow::buildMenusAndToolbar() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open session..."), this, &MainWindow::chooseSession);
  open->setShortcut(QKeySequence::Open);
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
  view_menu->addAction(sessions_dock_->toggleViewAction());

  QToolBar* bar = addToolBar(tr("View"));
  bar->setObjectName(QStringLiteral("view_toolbar"));
  bar->addAction(open);
  bar->addWidget(colour_combo_);
  bar->addAction(reset);
}

void MainWindow::chooseSession() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open session folder"));
  if (dir.isEmpty() || !openSession(dir)) return;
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
  plant_id_ = QString::fromStdString(loaded->manifest.plant.id);
  last_error_.clear();

  if (!colourModeAvailable(mode_)) mode_ = ColourMode::Height;
  scene_->setColourMode(mode_);
  syncColourControls();
  summary_label_->setText(summary());
  const QString note = QString::fromStdString(scene_->cloud().note);
  statusBar()->showMessage(note.isEmpty() ? tr("Opened %1").arg(dir) : note);
  resetView();
  emit sessionOpened(dir);
  return true;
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
  return mode != ColourMode::TruthLabel || (scene_ && scene_->cloud().hasTruthLabels());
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

QString MainWindow::summary() const {
  if (!scene_) return tr("No session open");
  return tr("Plant %1 | %2 views | %3 points")
      .arg(plant_id_.isEmpty() ? tr("(no id)") : plant_id_)
      .arg(scene_->cloud().T_base_tof.size())
      .arg(QLocale().toString(static_cast<qulonglong>(scene_->pointCount())));
}

void MainWindow::resetView() {
  if (scene_) {
    scene_->aimCamera(view_->renderer());
    view_->update();
  } else {
    view_->resetCamera();
  }
}

void MainWindow::syncColourControls() {
  const bool truth = colourModeAvailable(ColourMode::TruthLabel);
  const QString why = scene_ ? QString::fromStdString(scene_->cloud().note) : tr("No session open");
  const QSignalBlocker block(colour_combo_);
  if (auto* model = qobject_cast<QStandardItemModel*>(colour_combo_->model())) {
    QStandardItem* item = model->item(indexOf(ColourMode::TruthLabel));
    item->setEnabled(truth);
    item->setToolTip(truth ? QString() : why);
  }
  colour_combo_->setCurrentIndex(indexOf(mode_));
  const QList<QAction*> actions = colour_actions_->actions();
  actions[indexOf(ColourMode::TruthLabel)]->setEnabled(truth);
  actions[indexOf(ColourMode::TruthLabel)]->setToolTip(truth ? QString() : why);
  actions[indexOf(mode_)]->setChecked(true);
}

void MainWindow::showError(const QString& message) {
  last_error_ = message;
  statusBar()->showMessage(message);
  qWarning("%s", qPrintable(message));
}

}  // namespace phenoarm::ui
