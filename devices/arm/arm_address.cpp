// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/arm_address.h"

#include <charconv>

namespace phenoarm::devices {

core::Result<ArmAddress> parseArmAddress(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return core::makeError(core::ErrorCode::InvalidInput,
                           "Arm address \"" + std::string(text) + "\": " + why +
                               "; give HOST:PORT, e.g. 127.0.0.1:10001.");
  };
  ArmAddress a;
  const std::size_t colon = text.find(':');
  a.host = std::string(text.substr(0, colon));
  if (a.host.empty()) return bad("the host is empty");
  if (colon == std::string_view::npos) return a;
  const std::string_view port = text.substr(colon + 1);
  if (port.find(':') != std::string_view::npos) return bad("more than one ':'");
  unsigned v = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), v);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || v < 1 || v > 65535)
    return bad("the port must be a number 1..65535");
  a.port = static_cast<std::uint16_t>(v);
  return a;
}

}  // namespace phenoarm::devices
