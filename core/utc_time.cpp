// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/utc_time.h"

#include <chrono>
#include <cstdio>
#include <ctime>

namespace phenoarm::core {

std::string utcNow(bool with_millis) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);  // the reentrant form: acquisitions and imports run on several threads
  char text[40];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  std::string out = text;
  if (with_millis) {
    const auto ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    char frac[8];
    std::snprintf(frac, sizeof frac, ".%03d", static_cast<int>(ms));
    out += frac;
  }
  return out + "Z";
}

}  // namespace phenoarm::core
