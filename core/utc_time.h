// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

namespace phenoarm::core {

/// The current time as the session format writes it, ISO 8601 UTC: "2026-12-14T10:03:22Z",
/// or with milliseconds "2026-12-14T10:03:22.125Z". Thread-safe.
std::string utcNow(bool with_millis = false);

}  // namespace phenoarm::core
