// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/process_worker.h"

#include <exception>
#include <filesystem>
#include <string_view>

namespace phenoarm::ui {
namespace {

// core's progress interface turned into the worker's signals; called on the worker thread.
class SignalProgress final : public core::Progress {
 public:
  SignalProgress(ProcessWorker& worker, const QString& dir, const std::atomic<bool>& cancel)
      : worker_(worker), dir_(dir), cancel_(cancel) {}
  void report(double fraction, std::string_view stage) override {
    emit worker_.progressed(dir_, fraction, QString::fromUtf8(stage.data(), static_cast<qsizetype>(stage.size())));
  }
  bool cancelled() const override { return cancel_.load(); }

 private:
  ProcessWorker& worker_;
  QString dir_;
  const std::atomic<bool>& cancel_;
};

}  // namespace

ProcessWorker::ProcessWorker(const std::atomic<bool>& cancel) : cancel_(cancel) {}

void ProcessWorker::process(const QString& dir, const core::PipelineParams& params) {
  SignalProgress progress(*this, dir, cancel_);
  QString error;
  try {
    const auto traits = core::processSession(std::filesystem::path(dir.toStdString()), params, progress);
    if (!traits) error = QString::fromStdString(traits.error().message);
  } catch (const std::exception& bug) {
    // A bug in the pipeline must not take the workstation down with it: an exception that
    // leaves a Qt thread's event loop terminates the process, losing what the user sees.
    error = tr("internal error in the pipeline (a bug; please report it with this session): %1")
                .arg(QString::fromUtf8(bug.what()));
  }
  emit finished(dir, error);
}

}  // namespace phenoarm::ui
