// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_processor.h"

#include "ui/background_priority.h"
#include "ui/process_worker.h"

namespace phenoarm::ui {

SessionProcessor::SessionProcessor(QObject* parent)
    : QObject(parent), worker_(std::make_unique<ProcessWorker>(cancel_)) {
  thread_.setObjectName(QStringLiteral("session_processor"));
  worker_->moveToThread(&thread_);
  connect(worker_.get(), &ProcessWorker::progressed, this, &SessionProcessor::progressed);
  connect(worker_.get(), &ProcessWorker::finished, this, &SessionProcessor::onFinished);
  thread_.start();
  runAtBackgroundPriority(worker_.get());
}

SessionProcessor::~SessionProcessor() {
  cancel_ = true;
  thread_.quit();
  thread_.wait();
  // The thread has stopped, so the worker can be destroyed from here.
  worker_.reset();
}

bool SessionProcessor::start(const QString& dir, const core::PipelineParams& params) {
  if (busy() || dir.isEmpty()) return false;
  cancel_ = false;
  running_dir_ = dir;
  ProcessWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker, dir, params] { worker->process(dir, params); }, Qt::QueuedConnection);
  return true;
}

void SessionProcessor::cancel() {
  if (busy()) cancel_ = true;
}

void SessionProcessor::onFinished(const QString& dir, const QString& error) {
  running_dir_.clear();
  if (error.isEmpty()) {
    emit succeeded(dir);
  } else {
    emit failed(dir, error);
  }
}

}  // namespace phenoarm::ui
