// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/result.h"

namespace phenoarm::devices {

/// A controller address as the command line and the GUI take it.
struct ArmAddress {
  std::string host;
  std::uint16_t port = 10001;
};

/// Parses "HOST:PORT" or "HOST" (port 10001, the first R-protocol port). Fails with
/// InvalidInput for an empty host, a port that is not 1..65535, or extra colons.
core::Result<ArmAddress> parseArmAddress(std::string_view text);

}  // namespace phenoarm::devices
