// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/background_priority.h"

#include <sys/resource.h>
#include <unistd.h>

#include <QMetaObject>
#include <QObject>

namespace phenoarm::ui {

void runAtBackgroundPriority(QObject* object) {
  QMetaObject::invokeMethod(object, [] { setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10); });
}

}  // namespace phenoarm::ui
