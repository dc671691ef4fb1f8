// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/ctrl_c.h"

#include <csignal>
#include <iostream>

#include <atomic>
#include <unistd.h>

namespace phenoarm::app {
namespace {

std::atomic<bool> g_ctrl_c{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler needs a lock-free flag");

extern "C" void onCtrlC(int) {
  g_ctrl_c = true;
}

}  // namespace

void catchCtrlC() {
  struct sigaction action {};
  action.sa_handler = onCtrlC;
  sigaction(SIGINT, &action, nullptr);
}

bool ctrlCPressed() {
  return g_ctrl_c;
}

TerminalProgress::TerminalProgress() : interactive_(::isatty(STDERR_FILENO) != 0) {}

void TerminalProgress::report(double fraction, std::string_view stage) {
  if (!interactive_) return;
  std::cerr << "\r" << static_cast<int>(fraction * 100) << "% " << stage << "\033[K" << std::flush;
}

void TerminalProgress::finish() const {
  if (interactive_) std::cerr << "\r\033[K" << std::flush;
}

}  // namespace phenoarm::app
