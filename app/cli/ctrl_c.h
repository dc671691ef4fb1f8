// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string_view>

#include "core/progress.h"

namespace phenoarm::app {

/// From now on Ctrl-C (SIGINT) sets a flag instead of ending the program, so a run that moves
/// the arm can stop it and keep what it recorded.
void catchCtrlC();

/// Whether Ctrl-C was pressed since catchCtrlC().
bool ctrlCPressed();

/// Progress of a long command: the stage on one terminal line of stderr (nothing when stderr
/// is not a terminal); cancelled by Ctrl-C.
class TerminalProgress final : public core::Progress {
 public:
  TerminalProgress();
  void report(double fraction, std::string_view stage) override;
  bool cancelled() const override { return ctrlCPressed(); }
  /// Clears the progress line.
  void finish() const;

 private:
  bool interactive_;
};

}  // namespace phenoarm::app
