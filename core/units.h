// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace phenoarm::core {

/// Unit factors for where values leave the program in `_mm`, `_mm2` and `_deg` fields.
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kMmPerM = 1e3;
inline constexpr double kMm2PerM2 = 1e6;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

}  // namespace phenoarm::core
