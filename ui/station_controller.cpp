// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/station_controller.h"

#include "ui/background_priority.h"

namespace phenoarm::ui {

StationController::StationController(QObject* parent)
    : QObject(parent), worker_(std::make_unique<StationWorker>()) {
  thread_.setObjectName(QStringLiteral("station_worker"));
  worker_->moveToThread(&thread_);
  // Connected first, so scanning() is false by the time other receivers see the signal.
  connect(worker_.get(), &StationWorker::scanFinished, this, [this] { scanning_plant_.clear(); });
  qRegisterMetaType<LeafOutcome>();
  connect(worker_.get(), &StationWorker::leafWorkFinished, this, [this] { leaf_busy_ = false; });
  thread_.start();
  runAtBackgroundPriority(worker_.get());
}

StationController::~StationController() {
  worker_->requestStop();
  StationWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker] { worker->disconnectArm(); }, Qt::QueuedConnection);
  thread_.quit();
  thread_.wait();
  // The thread has stopped, so the worker can be destroyed from here.
  worker_.reset();
}

void StationController::connectArm(const QString& host, quint16 port, int override_percent) {
  StationWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker, host, port, override_percent] {
    worker->connectArm(host, port, override_percent);
  },
                            Qt::QueuedConnection);
}

void StationController::disconnectArm() {
  StationWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker] { worker->disconnectArm(); }, Qt::QueuedConnection);
}

bool StationController::scan(const ScanRequest& request) {
  if (scanning() || request.plant_id.isEmpty()) return false;
  scanning_plant_ = request.plant_id;
  worker_->clearStop();
  StationWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker, request] { worker->scan(request); },
                            Qt::QueuedConnection);
  return true;
}

bool StationController::leafWork(LeafAction action, const LeafRequest& request) {
  if (scanning() || leaf_busy_ || request.session_dir.isEmpty() || request.leaf_index <= 0)
    return false;
  leaf_busy_ = true;
  worker_->clearStop();
  StationWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker, action, request] { worker->leafWork(action, request); },
                            Qt::QueuedConnection);
  return true;
}

void StationController::stop() {
  worker_->requestStop();
  if (scanning() || leaf_busy_) return;  // the scan or leaf action stops the arm and ends cancelled
  StationWorker* worker = worker_.get();
  QMetaObject::invokeMethod(worker, [worker] { worker->stopArm(); }, Qt::QueuedConnection);
}

}  // namespace phenoarm::ui
