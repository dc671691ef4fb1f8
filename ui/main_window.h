// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>

#include <QMainWindow>
#include <QString>
#include <QStringList>

#include "core/diagnosis.h"
#include "core/result.h"
#include "ui/leaf_work.h"
#include "ui/point_colours.h"
#include "ui/station_settings.h"

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;
class QLabel;
class QListWidget;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QToolButton;

namespace phenoarm::ui {

class ConnectionPanel;
class LeafPanel;
class PlantQueuePanel;
class ScanWorkflow;
class SessionProcessor;
class SessionScene;
class StationController;
class TraitPanel;
class VtkView;

/// The workstation's main window: a 3D view of one session, a colour-mode switch, a trait
/// table beside the view, a list of sessions to switch between, the station dock (connection
/// panel, plant queue, the thesis's "Acquire 3D data", "Process 3D data", "Compute
/// parameters" and "Scan plant"), Stop, and a log. It only assembles and wires: loading and
/// processing are core's, the devices run on StationController's thread, the pipeline on
/// SessionProcessor's, the workflow is ScanWorkflow's, drawing is SessionScene's, the table
/// is TraitPanel's. GUI thread only.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  /// Cancels a processing run in progress and waits for it to stop.
  ~MainWindow() override;

  /// Loads the session folder `dir` and shows it, with its results when it was processed
  /// (then in Segmented mode). If the session cannot be loaded, the scene shown so far
  /// stays, the error (core's message, naming the file and problem) goes to the status bar
  /// and the log, lastError() returns it, and the result is false. If only its results are
  /// unreadable (e.g. a corrupt results/traits.json), the raw views are shown, the result is
  /// true, and the error is reported the same way. No dialog is shown.
  bool openSession(const QString& dir);

  /// Lists the sessions in `folder` (its subfolders with a session.json, by name) in the
  /// Sessions dock and opens the first. False, with the reason in the log, when there is none.
  bool openSessionFolder(const QString& folder);
  /// The sessions listed in the Sessions dock.
  QStringList sessionList() const;
  /// "Reprocess listed sessions": the pipeline and the parameters for each listed session.
  QAction* reprocessAllAction() const { return reprocess_all_action_; }

  /// Lists `dirs` in the Sessions dock with the first selected, without opening it; choosing
  /// another entry opens that one. Paths are not checked here.
  void setSessionList(const QStringList& dirs);

  /// Colours the points by `mode`. TruthLabel is refused (returns false) when the session
  /// has no truth labels, Segmented when it has no segmented cloud; the mode then stays.
  bool setColourMode(ColourMode mode);
  /// The colour mode in force: Segmented for a processed session, otherwise Height until
  /// changed.
  ColourMode colourMode() const { return mode_; }
  /// Whether `mode` can be chosen for the session shown (View and Height always can).
  bool colourModeAvailable(ColourMode mode) const;

  /// Saves the 3D view as rendered now to `path` (PNG). False, with the reason shown, when
  /// the file cannot be written.
  bool saveScreenshot(const QString& path);

  /// The last error shown (opening, reading results, processing); empty after a clean open.
  QString lastError() const { return last_error_; }
  /// The status-bar summary: plant id, view count, point count.
  QString summary() const;
  /// The folder of the session shown, empty before one was opened.
  QString sessionDir() const { return session_dir_; }
  /// Whether a processing run is in progress.
  bool processing() const;

  /// The 3D view.
  VtkView* view() const { return view_; }
  /// The trait table.
  TraitPanel* traitPanel() const { return trait_panel_; }
  /// The "Process 3D data" action (toolbar and Process menu).
  QAction* processAction() const { return process_action_; }
  /// "Scan plant", "Acquire 3D data", "Compute parameters", Stop and Cancel.
  QAction* scanAction() const { return scan_action_; }
  QAction* acquireAction() const { return acquire_action_; }
  QAction* computeAction() const { return compute_action_; }
  QAction* stopAction() const { return stop_action_; }
  QAction* cancelAction() const { return cancel_action_; }
  ConnectionPanel* connectionPanel() const { return connection_panel_; }
  /// The Leaf dock: leaf selector, Acquire, Take color image, Diagnose, Gripping.
  LeafPanel* leafPanel() const { return leaf_panel_; }
  /// Whether a leaf action or a diagnosis runs.
  bool leafBusy() const;
  PlantQueuePanel* queuePanel() const { return queue_panel_; }
  ScanWorkflow* workflow() const { return workflow_.get(); }
  /// The log panel's text.
  QString logText() const;
  /// Where scans are written, and the trait database (defaults: beside
  /// core::defaultTraitDatabasePath(), sessions/ and traits.sqlite).
  void setSessionsRoot(const QString& dir);
  void setDatabasePath(const QString& path);
  /// Wait at each view before capturing, milliseconds (default 200).
  void setSettleMs(int ms);
  /// Puts `settings` in force: controller address (for the next Connect), speed override,
  /// sessions folder, trait database, calibration, view plan, ToF source and pipeline
  /// parameters. A calibration file that cannot be read is reported and the thesis's
  /// mounting stays; false then.
  bool applySettings(const StationSettings& settings);
  /// Shows `message` in the status bar and the log (e.g. a setting that fell back to its
  /// default).
  void showWarning(const QString& message) { showError(message); }
  /// The settings in force.
  const StationSettings& settings() const { return settings_; }
  /// The scene shown, or nullptr before a session was opened.
  const SessionScene* scene() const { return scene_.get(); }

 signals:
  /// A session was loaded and is now shown.
  void sessionOpened(const QString& dir);
  /// A processing run of `dir` ended; on success its results are shown if it is the session
  /// shown. `error` is empty on success.
  void processingFinished(const QString& dir, const QString& error);

 public slots:
  /// Asks for a session folder and opens it.
  void chooseSession();
  /// Looks at the scene from the recording cameras' side and fits it into the view.
  void resetView();
  /// Runs the pipeline on the session shown, on the worker thread; when it ends the results
  /// are reloaded into the view and the table. Does nothing while a run is busy.
  void processSession();
  /// Records the shown session's traits in the trait database and shows them.
  void computeParameters();
  /// Stops the arm (servo off) and cancels what runs.
  void stopStation();
  /// Opens the trait export dialog on the trait database.
  void exportTraits();
  void showHistory();
  void calibrateMounting();
  /// Opens the settings dialog; on OK saves (QSettings), applies and, when asked,
  /// reprocesses the session shown with the new pipeline parameters.
  void editSettings();
  /// Runs a leaf action on the leaf chosen in the Leaf dock (on the station's thread).
  void startLeafAction(phenoarm::ui::LeafAction action);
  /// Diagnoses the shown session's leaf images in the background, writes the call to its
  /// traits.json and shows it.
  void diagnoseSession();

 protected:
  /// Fits the scene once the window has its size: a session opened before show() was fitted
  /// to the view's provisional shape.
  void showEvent(QShowEvent* event) override;

 private:
  void buildStationDock();
  void buildLeafDock();
  void onLeafWorkFinished(const LeafOutcome& outcome);
  /// The model in force: Settings' file, else the built-in one.
  core::Result<core::DiagnosisModel> diagnosisModel() const;
  void buildStationActions(QMenu* menu);
  void buildLogDock();
  void wireStation();
  void syncStationActions();
  void addToSessionList(const QString& dir);
  void appendLog(const QString& line);
  void onWorkflowFinished(const QString& error);
  void buildMenusAndToolbar();
  void buildTraitDock();
  void syncColourControls();
  QString loadResults();
  void onProcessingEnded(const QString& dir, const QString& error);
  void highlightLeaf(int leaf_index);
  void showError(const QString& message);

  VtkView* view_ = nullptr;
  QComboBox* colour_combo_ = nullptr;
  QActionGroup* colour_actions_ = nullptr;
  QAction* process_action_ = nullptr;
  QLabel* summary_label_ = nullptr;
  QProgressBar* progress_bar_ = nullptr;
  QDockWidget* sessions_dock_ = nullptr;
  QListWidget* sessions_list_ = nullptr;
  QDockWidget* traits_dock_ = nullptr;
  TraitPanel* trait_panel_ = nullptr;
  QAction* scan_action_ = nullptr;
  QAction* acquire_action_ = nullptr;
  QAction* compute_action_ = nullptr;
  QAction* stop_action_ = nullptr;
  QAction* cancel_action_ = nullptr;
  QAction* reprocess_all_action_ = nullptr;
  QToolButton* cancel_button_ = nullptr;
  ConnectionPanel* connection_panel_ = nullptr;
  PlantQueuePanel* queue_panel_ = nullptr;
  LeafPanel* leaf_panel_ = nullptr;
  QDockWidget* leaf_dock_ = nullptr;
  bool diagnosing_ = false;
  QDockWidget* station_dock_ = nullptr;
  QDockWidget* log_dock_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  std::unique_ptr<SessionProcessor> processor_;
  std::unique_ptr<StationController> station_;
  std::unique_ptr<ScanWorkflow> workflow_;
  std::unique_ptr<SessionScene> scene_;
  ColourMode mode_ = ColourMode::Height;  ///< the most legible first view of a raw scan
  QString session_dir_;
  /// A session Scan plant recorded and is processing: opened when the processing ends.
  QString scanned_unopened_;
  QString plant_id_;
  QString segmented_note_;  ///< why Segmented is unavailable
  QString last_error_;
  bool shown_ = false;
  StationSettings settings_;
};

}  // namespace phenoarm::ui
