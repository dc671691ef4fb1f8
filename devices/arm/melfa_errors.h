// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

/// Controller error numbers this program knows, with their texts and levels.
namespace phenoarm::devices {

/// Error numbers named in melfa-r-protocol.md §7 (texts from Palatis/Melfa.Robot
/// ErrorMessages.resx as quoted there), plus two simulator-defined ones marked below.
namespace melfa_error {
inline constexpr int kEmergencyStopExternal = 50;
inline constexpr int kEmergencyStopPanel = 61;
inline constexpr int kEmergencyStopTeachBox = 70;
inline constexpr int kServoOff = 2000;
inline constexpr int kStartOutOfRange = 2601;
inline constexpr int kDestinationOutOfRange = 2602;
inline constexpr int kIntermediateOutOfRange = 2603;
inline constexpr int kIllegalPosition = 2800;
inline constexpr int kUnreachablePosition = 2801;
inline constexpr int kUnreachablePosition2 = 2802;
inline constexpr int kPostureFlagsDisagree = 2810;
inline constexpr int kCannotExecuteDuringError = 5600;
inline constexpr int kBusy = 5640;
inline constexpr int kOperationDisabled = 6020;
/// Simulator-defined: a command the simulator does not implement or cannot parse.
inline constexpr int kSimBadCommand = 8100;
/// Simulator-defined: a MOV/MVS names a position variable never assigned.
inline constexpr int kSimUndefinedVariable = 8110;
}  // namespace melfa_error

/// The text for a controller error number, or an empty string when it is not in the table
/// (then ask the controller with ERRORMES<no>).
std::string melfaErrorText(int number);

/// The level of an error: 1 high (emergency stops, servo turned off), 2 low otherwise.
int melfaErrorLevel(int number);

}  // namespace phenoarm::devices
