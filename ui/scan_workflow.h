// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QThreadPool>

#include "core/pipeline.h"
#include "ui/station_worker.h"
#include <QString>
#include <QStringList>

namespace phenoarm::ui {

class PlantQueueModel;
class SessionProcessor;
class StationController;

/// The thesis's workflow for the queue's current plant: "Acquire 3D data" (the arm moves the
/// ToF camera through the views and a session is recorded), "Process 3D data" (the pipeline
/// segments and measures it, writing results/), "Compute parameters" (the traits go into the
/// trait database and the table), and "Scan plant" doing all three. It only sequences: the
/// devices run on the StationController's thread, the pipeline on the SessionProcessor's,
/// so the GUI thread never waits. One run at a time. GUI thread only.
class ScanWorkflow : public QObject {
  Q_OBJECT

 public:
  /// The step running.
  enum class Step { Idle, Acquiring, Processing, Recording };

  /// Uses (does not own) the station, the processor and the queue; all must outlive it.
  ScanWorkflow(StationController& station, SessionProcessor& processor, PlantQueueModel& queue,
               QObject* parent = nullptr);
  /// Waits for a database write in progress.
  ~ScanWorkflow() override;

  /// Where new sessions are written (created when missing).
  void setSessionsRoot(const QString& dir) { sessions_root_ = dir; }
  QString sessionsRoot() const { return sessions_root_; }
  /// The SQLite trait database the parameters go into.
  void setDatabasePath(const QString& path) { database_path_ = path; }
  QString databasePath() const { return database_path_; }
  /// The view plan, settle time, calibration and ToF source of the next scans (the plant
  /// fields and out_root of `scan` are ignored).
  void setScanOptions(const ScanRequest& scan);
  /// Wait at each view before capturing, milliseconds (vibration dies down).
  void setSettleMs(int ms);
  /// The pipeline parameters of the next processing runs.
  void setPipelineParams(const core::PipelineParams& params) { pipeline_ = params; }

  /// Acquire, process and compute for the current plant. False (nothing starts) while a
  /// run is busy, with no current plant, or when the sessions folder cannot be made.
  bool scanPlant();
  /// Acquire only: the session is recorded and opened, not processed.
  bool acquirePlant();
  /// Processes the session in `dir` (rewriting its results/) and then computes its
  /// parameters. False while a run is busy.
  bool processSession(const QString& dir);
  /// Reprocesses each session of `dirs` in turn (replay), computing its parameters; one
  /// failure does not stop the others, and finished() then names how many failed. Cancel
  /// stops the run in progress and starts no more. False while a run is busy.
  bool processSessions(const QStringList& dirs);
  /// Records the processed session in `dir` in the trait database (replacing its rows
  /// when it was recorded before) on a helper thread, then reports parametersComputed() and
  /// finished(); an unprocessed session or an unusable database ends in finished(error).
  /// False, starting nothing, while a run is busy.
  bool computeParameters(const QString& dir);
  /// Cancels the run: an acquisition stops the arm and keeps the views recorded so far in
  /// the session's `.partial` folder (no session is created), a processing run stops and
  /// leaves the previous results.
  void cancel();

  Step step() const { return step_; }
  bool busy() const { return step_ != Step::Idle; }

 signals:
  /// The run is at `fraction` (0..1) of `stage` ("Acquire 3D data: view 2 of 3 ...").
  void progressed(double fraction, const QString& stage);
  /// A session was recorded in `dir`; `processing_follows` when Scan plant goes on to process
  /// it (the window then shows it once, with its results, instead of twice).
  void sessionAcquired(const QString& dir, bool processing_follows);
  /// The traits of `dir` are in the database and ready to show.
  void parametersComputed(const QString& dir);
  /// The run ended; `error` is empty on success, else says what happened and what to do.
  void finished(const QString& error);
  /// A line for the log panel.
  void logged(const QString& line);

 private:
  bool startAcquisition(bool then_process);
  void onScanFinished(const QString& plant_id, const QString& session_dir, const QString& error);
  bool startProcessing(const QString& dir, int row);
  void onProcessed(const QString& dir, const QString& error);
  void startRecording(const QString& dir);
  void finishSession(const QString& dir, const QString& problem, bool processed);
  void end(const QString& error);
  /// Any thread: imports `dir` into `database`; returns the problem, or empty and the log line.
  static QString recordSession(const QString& database, const QString& dir, QString& log_line);

  StationController& station_;
  SessionProcessor& processor_;
  PlantQueueModel& queue_;
  QString sessions_root_;
  QString database_path_;
  ScanRequest scan_options_;
  core::PipelineParams pipeline_;
  Step step_ = Step::Idle;
  bool process_after_acquire_ = false;
  int row_ = -1;            ///< the queue row of the run, -1 for a session opened from disk
  QString processing_dir_;  ///< the session this workflow asked the processor for
  QStringList batch_;       ///< sessions of processSessions() not started yet
  int batch_total_ = 0;     ///< sessions of the batch running, 0 when none
  QStringList batch_failures_;
  QThreadPool recorder_;  ///< the database writes, off the GUI thread
};

}  // namespace phenoarm::ui
