// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

class QObject;

namespace phenoarm::ui {

/// Lowers the scheduling priority (Linux nice 10, per thread) of the thread `object` lives in,
/// from that thread. On a two-core station the pipeline and the simulated devices would
/// otherwise take the core the event loop and the software renderer need; work that waits on
/// real devices loses nothing by it.
void runAtBackgroundPriority(QObject* object);

}  // namespace phenoarm::ui
