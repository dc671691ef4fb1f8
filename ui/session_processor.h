// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>
#include <memory>

#include <QObject>
#include <QString>
#include <QThread>

#include "core/pipeline.h"

namespace phenoarm::ui {

class ProcessWorker;

/// Processes one session at a time on its own worker thread (a ProcessWorker in a QThread),
/// so the GUI thread never waits for the pipeline. Create, use and destroy it on the GUI
/// thread; its signals arrive there.
class SessionProcessor : public QObject {
  Q_OBJECT

 public:
  explicit SessionProcessor(QObject* parent = nullptr);
  /// Cancels a run in progress and waits for the worker thread to stop.
  ~SessionProcessor() override;

  /// Starts processing the session in `dir` (core::processSession with `params`), which
  /// rewrites its results/ folder. Returns false, and starts nothing, while a run is busy.
  bool start(const QString& dir, const core::PipelineParams& params = core::PipelineParams{});
  /// Asks the run in progress to stop; it then ends with failed().
  void cancel();
  /// Whether a run is in progress.
  bool busy() const { return !running_dir_.isEmpty(); }
  /// The session being processed, empty when idle.
  QString runningDir() const { return running_dir_; }

 signals:
  /// The run of `dir` reached `fraction` (0..1), now in `stage`.
  void progressed(const QString& dir, double fraction, const QString& stage);
  /// The run of `dir` wrote results/traits.json and results/segmented.pcd.
  void succeeded(const QString& dir);
  /// The run of `dir` failed with `message` (core's, naming the file and problem).
  void failed(const QString& dir, const QString& message);

 private:
  void onFinished(const QString& dir, const QString& error);

  std::atomic<bool> cancel_{false};
  QThread thread_;
  std::unique_ptr<ProcessWorker> worker_;
  QString running_dir_;
};

}  // namespace phenoarm::ui
