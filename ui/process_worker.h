// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>

#include <QObject>
#include <QString>

#include "core/pipeline.h"

namespace phenoarm::ui {

/// Runs core::processSession on the thread it lives in (SessionProcessor's worker thread)
/// and reports through queued signals. It holds no state between runs.
class ProcessWorker : public QObject {
  Q_OBJECT

 public:
  /// `cancel` is read during every run; it must outlive the worker.
  explicit ProcessWorker(const std::atomic<bool>& cancel);

  /// Processes the session in `dir` with `params`, writing its results/ folder. Emits
  /// progressed() during the run and finished() once at the end; an exception from the
  /// pipeline (a bug) is caught and reported through finished() too. Call on the worker's
  /// thread.
  void process(const QString& dir, const core::PipelineParams& params);

 signals:
  /// `fraction` (0..1) of the run of `dir` is done; `stage` names the stage now running.
  void progressed(const QString& dir, double fraction, const QString& stage);
  /// The run of `dir` ended: `error` is empty on success, otherwise core's message (which
  /// names the file or problem), a note that it was cancelled, or the pipeline bug caught.
  void finished(const QString& dir, const QString& error);

 private:
  const std::atomic<bool>& cancel_;
};

}  // namespace phenoarm::ui
