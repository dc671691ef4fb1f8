// SPDX-License-Identifier: GPL-3.0-or-later
// phenoarm: the workstation GUI. `phenoarm [SESSION_DIR...]` opens the first session and,
// when there are several, lists them in the Sessions dock; a processed session opens on its
// segmentation and trait table.
#include <cstdio>
#include <memory>

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QPixmap>
#include <QSettings>
#include <QStringList>
#include <QTimer>

#include "core/freed_memory_reuse.h"
#include "ui/connection_panel.h"
#include "ui/main_window.h"
#include "ui/plant_queue_file.h"
#include "ui/plant_queue_model.h"
#include "ui/plant_queue_panel.h"
#include "ui/scan_workflow.h"
#include "ui/simulation_mode.h"
#include "ui/station_settings.h"
#include "ui/trait_panel.h"
#include "ui/vtk_view.h"

namespace {

// Qt aborts without a usable display; say what to do before it gets that far.
bool displayAvailable() {
  const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
  if (!platform.isEmpty() && !platform.startsWith("xcb"))
    return true;  // the user chose; Qt reports
  return !qEnvironmentVariableIsEmpty("DISPLAY");
}

// Restores the queue saved by the last run and saves every change to it from now on.
void keepPlantQueue(phenoarm::ui::MainWindow& window) {
  using namespace phenoarm::ui;
  auto path = defaultPlantQueuePath();
  if (!path) {
    window.showWarning(QString::fromStdString(path.error().message));
    return;
  }
  PlantQueueModel* model = window.queuePanel()->model();
  const auto restored = restorePlantQueue(*model, *path);
  if (!restored) window.showWarning(QString::fromStdString(restored.error().message));
  auto* autosave = new PlantQueueAutosave(*model, *path, &window);
  QObject::connect(autosave, &PlantQueueAutosave::saveFailed, &window, &MainWindow::showWarning);
}

}  // namespace

int main(int argc, char** argv) {
  phenoarm::core::keepFreedMemoryForReuse();
  phenoarm::ui::VtkView::setDefaultSurfaceFormat();
  if (!displayAvailable()) {
    std::fprintf(
        stderr,
        "phenoarm: no X display (DISPLAY is not set). Run it in a desktop session, over "
        "ssh -X, or headless with: xvfb-run -a -s \"-screen 0 1280x1024x24\" phenoarm ...\n");
    return 2;
  }
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("phenoarm"));
  QApplication::setApplicationVersion(QStringLiteral(PHENOARM_VERSION));
  QApplication::setOrganizationName(QStringLiteral("phenoarm"));  // QSettings: ~/.config/phenoarm/

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Maize phenotyping workstation: view and process recorded scan sessions."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("SESSION_DIR"),
                               QStringLiteral("Session folders; the first is opened."),
                               QStringLiteral("[SESSION_DIR...]"));
  const QCommandLineOption screenshot(
      QStringLiteral("screenshot"),
      QStringLiteral("Save the window to FILE (PNG) after the first rendered frame, then exit."),
      QStringLiteral("FILE"));
  parser.addOption(screenshot);
  const QCommandLineOption colour(
      QStringLiteral("colour"),
      QStringLiteral("Colour points by MODE: segmented (default for a processed session), "
                     "height (default otherwise), view or truth."),
      QStringLiteral("MODE"));
  parser.addOption(colour);
  const QCommandLineOption leaf(
      QStringLiteral("leaf"),
      QStringLiteral("Select leaf N in the trait table, highlighting it in the 3D view."),
      QStringLiteral("N"));
  parser.addOption(leaf);
  const QCommandLineOption simulate(
      QStringLiteral("simulate"),
      QStringLiteral("No hardware: start the controller simulator (as melfa-sim) on a free "
                     "loopback port, load the demo plant queue and connect."));
  parser.addOption(simulate);
  const QCommandLineOption scan_all(
      QStringLiteral("scan-all"),
      QStringLiteral("Once connected, scan every plant of the queue (with --screenshot: then "
                     "save the window and exit)."));
  parser.addOption(scan_all);
  parser.process(app);
  const QStringList sessions = parser.positionalArguments();

  // Declared before the window so that it outlives it: the window's arm turns the servo off
  // in the simulator as it closes.
  std::unique_ptr<phenoarm::ui::SimulationMode> simulation;
  phenoarm::ui::MainWindow window;
  {
    QSettings store;
    QStringList warnings;
    window.applySettings(phenoarm::ui::loadStationSettings(store, &warnings));
    for (const QString& w : warnings) window.showWarning(w);
  }
  window.show();
  if (parser.isSet(simulate)) {
    auto started = phenoarm::ui::SimulationMode::start(window);
    if (!started) {
      std::fprintf(stderr, "phenoarm: cannot start the simulation: %s\n", started.error().message.c_str());
      return 1;
    }
    simulation = std::move(*started);
  } else {
    // The day's queue survives a closed window or a crash; a demo never touches it.
    keepPlantQueue(window);
  }
  if (!sessions.isEmpty()) {
    // One session needs no list to switch between; the dock stays in the View menu.
    if (sessions.size() > 1) window.setSessionList(sessions);
    // A failure is already in the status bar and the log; without a session nothing to shoot.
    if (!window.openSession(sessions.first()) && parser.isSet(screenshot)) return 1;
  }
  const QString mode = parser.value(colour);
  using phenoarm::ui::ColourMode;
  if (mode == QLatin1String("view")) {
    window.setColourMode(ColourMode::View);
  } else if (mode == QLatin1String("height")) {
    window.setColourMode(ColourMode::Height);
  } else if (mode == QLatin1String("truth")) {
    if (!window.setColourMode(ColourMode::TruthLabel))
      std::fprintf(stderr, "phenoarm: this session has no truth labels\n");
  } else if (mode == QLatin1String("segmented")) {
    if (!window.setColourMode(ColourMode::Segmented))
      std::fprintf(stderr, "phenoarm: this session has no segmentation; process it first\n");
  } else if (!mode.isEmpty()) {
    std::fprintf(stderr, "phenoarm: unknown --colour %s; use segmented, view, height or truth\n",
                 qPrintable(mode));
    return 2;
  }
  if (parser.isSet(leaf)) {
    bool number = false;
    const int index = parser.value(leaf).toInt(&number);
    if (!number || index < 1) {
      std::fprintf(stderr, "phenoarm: --leaf wants a leaf number from 1\n");
      return 2;
    }
    window.traitPanel()->selectLeaf(index);
  }
  const QString shot_path = parser.value(screenshot);
  // Grab outside paintGL, a moment after a frame is on screen.
  auto shoot = [&window, shot_path] {
    QTimer::singleShot(300, &window, [&window, shot_path] {
      const bool saved = window.grab().save(shot_path, "PNG");
      if (!saved) std::fprintf(stderr, "phenoarm: cannot write the screenshot %s\n", qPrintable(shot_path));
      QApplication::exit(saved ? 0 : 1);
    });
  };
  if (parser.isSet(scan_all)) {
    // Scan plant for each queued plant in turn; a failed scan is in the queue and the log.
    QObject::connect(window.connectionPanel(), &phenoarm::ui::ConnectionPanel::readinessChanged, &window,
                     [&window](bool ready) {
                       if (ready) window.scanAction()->trigger();
                     },
                     Qt::SingleShotConnection);
    QObject::connect(window.workflow(), &phenoarm::ui::ScanWorkflow::finished, &window,
                     [&window, shoot, shot = !shot_path.isEmpty()] {
                       if (window.queuePanel()->model()->next()) {
                         window.scanAction()->trigger();
                       } else if (shot) {
                         shoot();
                       }
                     });
  } else if (!shot_path.isEmpty()) {
    QObject::connect(window.view(), &phenoarm::ui::VtkView::frameRendered, &app, shoot,
                     Qt::SingleShotConnection);
  }
  return QApplication::exec();
}
