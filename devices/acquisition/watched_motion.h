// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <chrono>

#include "core/progress.h"
#include "core/result.h"
#include "core/types.h"
#include "devices/arm/arm.h"

/// Arm motion that a cancel can interrupt, shared by the acquisition and leaf-imaging runs.
namespace phenoarm::devices {

/// The failures after which the driver has closed the connection and reconnects: a silent or
/// lost connection, or a reply it could not decode. A Timeout on a motion command leaves the
/// controller's state as unknown as a garbled reply does, and a retry sends the same checked
/// target again, so all three are retried alike; a persistent cause (a wrong service on the
/// port) fails again at the reconnect with the same Protocol message.
bool isRetryableArmError(core::ErrorCode code);

/// Arm::moveTo with a helper thread that turns progress.cancelled() into Arm::requestStop()
/// while the move runs (the only Arm call allowed from another thread). One request is enough:
/// it latches until the next run clears it.
core::Status watchedMove(Arm& arm, const core::Pose& target, const MoveOptions& options, core::Progress& progress);

/// watchedMove, retried up to `retries` times after a retryable error unless cancelled.
core::Status watchedMoveWithRetries(Arm& arm, const core::Pose& target, const MoveOptions& options, int retries,
                                    core::Progress& progress);

/// Sleeps `d` (the arm settling before a capture), returning false early when cancelled.
bool settleUnlessCancelled(std::chrono::milliseconds d, core::Progress& progress);

}  // namespace phenoarm::devices
