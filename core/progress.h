// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>
#include <string_view>

namespace phenoarm::core {

/// Progress and cancellation for long work, free of Qt (ui/ adapts it to signals).
/// Implementations must be safe to call from the worker thread doing the work.
class Progress {
 public:
  virtual ~Progress() = default;
  /// Reports that `fraction` (0..1) of the work is done, now in `stage`.
  virtual void report(double fraction, std::string_view stage) = 0;
  /// True once the caller asked the work to stop; long loops check it and return Cancelled.
  virtual bool cancelled() const = 0;
};

/// Progress that ignores reports and is never cancelled.
class NullProgress final : public Progress {
 public:
  void report(double, std::string_view) override {}
  bool cancelled() const override { return false; }
};

/// Progress whose cancel flag can be raised from any thread; reports are dropped.
class CancelFlag final : public Progress {
 public:
  void cancel() { cancelled_ = true; }
  void report(double, std::string_view) override {}
  bool cancelled() const override { return cancelled_; }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace phenoarm::core
