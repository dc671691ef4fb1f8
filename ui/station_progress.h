// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>
#include <string_view>

#include <QString>

#include "core/progress.h"
#include "ui/station_worker.h"

namespace phenoarm::ui {

/// A station job's progress as the worker's queued progressed() signal, cancelled by the
/// worker's stop flag (read from the drivers' helper threads too, hence atomic).
class StationProgress final : public core::Progress {
 public:
  StationProgress(StationWorker& worker, QString what, const std::atomic<bool>& stop)
      : worker_(worker), what_(std::move(what)), stop_(stop) {}
  void report(double fraction, std::string_view stage) override {
    emit worker_.progressed(what_, fraction,
                            QString::fromUtf8(stage.data(), static_cast<int>(stage.size())));
  }
  bool cancelled() const override { return stop_; }

 private:
  StationWorker& worker_;
  QString what_;
  const std::atomic<bool>& stop_;
};

}  // namespace phenoarm::ui
