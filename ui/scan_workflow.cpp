// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/scan_workflow.h"

#include <QDateTime>
#include <QDir>

#include "core/trait_store.h"
#include "ui/plant_queue_model.h"
#include "ui/session_processor.h"
#include "ui/station_controller.h"

namespace phenoarm::ui {
namespace {

/// The simulated plant a queue entry gets: a stable function of its id (FNV-1a), so a
/// plant rescanned tomorrow is the same simulated plant.
std::uint64_t simulatedSeedOf(const QString& plant_id) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : plant_id.toUtf8()) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return 1 + h % 1000000;
}

}  // namespace

ScanWorkflow::ScanWorkflow(StationController& station, SessionProcessor& processor,
                           PlantQueueModel& queue, QObject* parent)
    : QObject(parent), station_(station), processor_(processor), queue_(queue) {
  recorder_.setMaxThreadCount(1);  // one database writer
  connect(station_.worker(), &StationWorker::scanFinished, this, &ScanWorkflow::onScanFinished);
  connect(station_.worker(), &StationWorker::progressed, this,
          [this](const QString&, double fraction, const QString& stage) {
            if (step_ == Step::Acquiring) emit progressed(fraction, tr("Acquire 3D data: %1").arg(stage));
          });
  connect(&processor_, &SessionProcessor::progressed, this,
          [this](const QString& dir, double fraction, const QString& stage) {
            if (dir != processing_dir_) return;
            if (batch_total_ > 0) {
              const int done = batch_total_ - static_cast<int>(batch_.size()) - 1;
              emit progressed((done + fraction) / batch_total_,
                              tr("Process 3D data: session %1 of %2: %3").arg(done + 1).arg(batch_total_).arg(stage));
            } else {
              emit progressed(fraction, tr("Process 3D data: %1").arg(stage));
            }
          });
  connect(&processor_, &SessionProcessor::succeeded, this,
          [this](const QString& dir) { onProcessed(dir, QString()); });
  connect(&processor_, &SessionProcessor::failed, this, &ScanWorkflow::onProcessed);
}

ScanWorkflow::~ScanWorkflow() {
  // The task's queued continuation is dropped with this object; the write itself completes.
  recorder_.waitForDone();
}

void ScanWorkflow::setScanOptions(const ScanRequest& scan) {
  scan_options_ = scan;
}

void ScanWorkflow::setSettleMs(int ms) {
  scan_options_.settle_ms = ms;
}

bool ScanWorkflow::scanPlant() {
  return startAcquisition(true);
}

bool ScanWorkflow::acquirePlant() {
  return startAcquisition(false);
}

bool ScanWorkflow::startAcquisition(bool then_process) {
  const int row = queue_.currentRow();
  if (busy() || row < 0 || station_.scanning()) return false;
  if (!QDir().mkpath(sessions_root_)) {
    emit logged(tr("Cannot create the sessions folder %1: choose another in Settings.").arg(sessions_root_));
    return false;
  }
  const QueuedPlant& plant = queue_.plantAt(row);
  ScanRequest request = scan_options_;
  request.plant_id = plant.id;
  request.batch = plant.batch;
  request.treatment = plant.treatment;
  request.out_root = sessions_root_;
  request.seed = simulatedSeedOf(plant.id);
  if (!station_.scan(request)) return false;
  row_ = row;
  process_after_acquire_ = then_process;
  step_ = Step::Acquiring;
  queue_.setStatus(row, PlantStatus::Scanning);
  emit progressed(0, tr("Acquire 3D data: moving to the first view"));
  return true;
}

void ScanWorkflow::onScanFinished(const QString& plant_id, const QString& session_dir, const QString& error) {
  if (step_ != Step::Acquiring) return;
  if (!error.isEmpty()) {
    if (row_ >= 0) queue_.setStatus(row_, PlantStatus::Failed, error);
    return end(tr("Scanning %1 failed: %2").arg(plant_id, error));
  }
  emit sessionAcquired(session_dir, process_after_acquire_);
  if (!process_after_acquire_) {
    if (row_ >= 0)
      queue_.setStatus(row_, PlantStatus::Scanned, tr("Acquired, not processed"), session_dir,
                       QDateTime::currentDateTime());
    return end(QString());
  }
  if (!startProcessing(session_dir, row_)) {
    if (row_ >= 0)
      queue_.setStatus(row_, PlantStatus::Failed, tr("Recorded but not processed"), session_dir);
    return end(tr("Processing %1 could not start: another run is busy. Use Process 3D data.").arg(session_dir));
  }
}

bool ScanWorkflow::processSession(const QString& dir) {
  return !busy() && startProcessing(dir, -1);
}

bool ScanWorkflow::startProcessing(const QString& dir, int row) {
  if (!processor_.start(dir, pipeline_)) return false;
  row_ = row;
  step_ = Step::Processing;
  processing_dir_ = dir;
  emit progressed(0, tr("Process 3D data"));
  return true;
}

void ScanWorkflow::onProcessed(const QString& dir, const QString& error) {
  if (step_ != Step::Processing || dir != processing_dir_) return;
  processing_dir_.clear();
  if (!error.isEmpty()) return finishSession(dir, tr("Processing %1 failed: %2").arg(dir, error), false);
  startRecording(dir);
}

void ScanWorkflow::startRecording(const QString& dir) {
  step_ = Step::Recording;
  // Off the GUI thread: opening the file and the transaction's fsync take tens of ms.
  recorder_.start([this, dir, database = database_path_] {
    QString line;
    const QString problem = recordSession(database, dir, line);
    QMetaObject::invokeMethod(this, [this, dir, problem, line] {
      if (!line.isEmpty()) emit logged(line);
      finishSession(dir, problem, true);
    }, Qt::QueuedConnection);
  });
}

void ScanWorkflow::finishSession(const QString& dir, const QString& problem, bool processed) {
  if (row_ >= 0) {
    if (processed) {
      queue_.setStatus(row_, problem.isEmpty() ? PlantStatus::Scanned : PlantStatus::Failed, problem, dir,
                       QDateTime::currentDateTime());
    } else {
      queue_.setStatus(row_, PlantStatus::Failed, problem, dir);
    }
  }
  if (problem.isEmpty()) emit parametersComputed(dir);
  if (!problem.isEmpty() && batch_total_ > 0) {
    emit logged(problem);
    batch_failures_ << problem;
  }
  // The next session of a batch; one that cannot start is a failure of its own.
  while (!batch_.isEmpty()) {
    const QString next = batch_.takeFirst();
    if (startProcessing(next, -1)) return;
    batch_failures_ << tr("Processing %1 could not start").arg(next);
  }
  if (batch_total_ > 0) {
    const QString summary =
        batch_failures_.isEmpty()
            ? QString()
            : tr("%1 of %2 sessions failed; the first: %3")
                  .arg(batch_failures_.size())
                  .arg(batch_total_)
                  .arg(batch_failures_.first());
    batch_total_ = 0;
    batch_failures_.clear();
    return end(summary);
  }
  end(problem);
}

bool ScanWorkflow::processSessions(const QStringList& dirs) {
  if (busy() || dirs.isEmpty()) return false;
  batch_ = dirs;
  batch_total_ = static_cast<int>(dirs.size());
  batch_failures_.clear();
  while (!batch_.isEmpty())
    if (startProcessing(batch_.takeFirst(), -1)) return true;
  batch_total_ = 0;
  return false;
}

bool ScanWorkflow::computeParameters(const QString& dir) {
  if (busy() || dir.isEmpty()) return false;
  row_ = -1;
  startRecording(dir);
  return true;
}

void ScanWorkflow::cancel() {
  if (step_ == Step::Acquiring) station_.stop();
  if (step_ == Step::Processing) {
    batch_.clear();  // the rest of a batch is not started
    processor_.cancel();
  }
}

void ScanWorkflow::end(const QString& error) {
  step_ = Step::Idle;
  row_ = -1;
  if (!error.isEmpty()) emit logged(error);
  emit finished(error);
}

QString ScanWorkflow::recordSession(const QString& database, const QString& dir, QString& log_line) {
  auto store = core::TraitStore::open(database.toStdString());
  if (!store) return tr("The trait database cannot be used: %1").arg(QString::fromStdString(store.error().message));
  auto outcome = store->importSession(dir.toStdString());
  if (!outcome)
    return tr("Could not record %1 in the trait database: %2").arg(dir, QString::fromStdString(outcome.error().message));
  log_line = tr("%1 %2 in %3")
                 .arg(dir, *outcome == core::ImportOutcome::Replaced ? tr("replaced") : tr("recorded"), database);
  return QString();
}

}  // namespace phenoarm::ui
