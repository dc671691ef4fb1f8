// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>

#include <QObject>
#include <QString>
#include <QThread>

#include "ui/station_worker.h"

namespace phenoarm::ui {

/// The station's devices seen from the GUI thread: a StationWorker on its own thread, fed
/// through queued calls, so the GUI never waits on the arm or the camera. Create, use and
/// destroy it on the GUI thread; the worker's signals arrive there.
class StationController : public QObject {
  Q_OBJECT

 public:
  explicit StationController(QObject* parent = nullptr);
  /// Stops a scan in progress (servo off), shuts the arm down and joins the thread.
  ~StationController() override;

  void connectArm(const QString& host, quint16 port, int override_percent = 10);
  void disconnectArm();
  /// Queues the scan of `request`; returns false, starting nothing, while a scan runs.
  bool scan(const ScanRequest& request);
  /// Queues a leaf action; returns false, starting nothing, while a scan or a leaf action runs
  /// or without a session and leaf.
  bool leafWork(LeafAction action, const LeafRequest& request);
  /// Whether a leaf action is queued or running.
  bool leafBusy() const { return leaf_busy_; }
  /// Stop: during a scan it stops the motion at once (servo off) and the scan ends
  /// cancelled; otherwise it stops the arm and turns the servo off.
  void stop();
  /// Whether a scan is queued or running.
  bool scanning() const { return !scanning_plant_.isEmpty(); }
  /// The worker, for connecting to its signals (do not call its slots directly).
  const StationWorker* worker() const { return worker_.get(); }

 private:
  QThread thread_;
  std::unique_ptr<StationWorker> worker_;
  QString scanning_plant_;
  bool leaf_busy_ = false;
};

}  // namespace phenoarm::ui
