// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/watched_motion.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace phenoarm::devices {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kCancelPoll{10};

}  // namespace

bool isRetryableArmError(core::ErrorCode code) {
  return code == core::ErrorCode::Timeout || code == core::ErrorCode::Io || code == core::ErrorCode::Protocol;
}

core::Status watchedMove(Arm& arm, const core::Pose& target, const MoveOptions& options, core::Progress& progress) {
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done) {
      if (progress.cancelled()) {
        arm.requestStop();
        break;
      }
      std::this_thread::sleep_for(kCancelPoll);
    }
  });
  core::Status s = arm.moveTo(target, options);
  done = true;
  watcher.join();
  return s;
}

core::Status watchedMoveWithRetries(Arm& arm, const core::Pose& target, const MoveOptions& options, int retries,
                                    core::Progress& progress) {
  core::Status moved = watchedMove(arm, target, options, progress);
  for (int attempt = 0;
       !moved && isRetryableArmError(moved.error().code) && attempt < retries && !progress.cancelled(); ++attempt)
    moved = watchedMove(arm, target, options, progress);
  return moved;
}

bool settleUnlessCancelled(std::chrono::milliseconds d, core::Progress& progress) {
  const auto end = Clock::now() + d;
  while (Clock::now() < end) {
    if (progress.cancelled()) return false;
    std::this_thread::sleep_for(std::min<Clock::duration>(kCancelPoll, end - Clock::now()));
  }
  return !progress.cancelled();
}

}  // namespace phenoarm::devices
