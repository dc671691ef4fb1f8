// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_errors.h"

namespace phenoarm::devices {

std::string melfaErrorText(int number) {
  namespace e = melfa_error;
  switch (number) {
    case e::kEmergencyStopExternal:
      return "External emergency stop";
    case e::kEmergencyStopPanel:
      return "Emergency stop on the operation panel";
    case e::kEmergencyStopTeachBox:
      return "Emergency stop on the teaching box";
    case e::kServoOff:
      return "Servo is OFF";
    case e::kStartOutOfRange:
      return "Start position is outside the operating range";
    case e::kDestinationOutOfRange:
      return "Destination position is outside the operating range";
    case e::kIntermediateOutOfRange:
      return "Intermediate position is outside the operating range";
    case e::kIllegalPosition:
      return "Illegal position data";
    case e::kUnreachablePosition:
    case e::kUnreachablePosition2:
      return "Position data cannot be reached";
    case e::kPostureFlagsDisagree:
      return "Posture flags (FL1) do not agree with the position";
    case e::kCannotExecuteDuringError:
      return "Cannot execute during an error";
    case e::kBusy:
      return "Cannot execute during operation";
    case e::kOperationDisabled:
      return "Operation disabled (no operation right; send CNTLON)";
    case e::kSimBadCommand:
      return "Command not understood (simulator)";
    case e::kSimUndefinedVariable:
      return "Position variable not defined (simulator)";
    default:
      return {};
  }
}

int melfaErrorLevel(int number) {
  namespace e = melfa_error;
  return number == e::kEmergencyStopExternal || number == e::kEmergencyStopPanel ||
                 number == e::kEmergencyStopTeachBox
             ? 1
             : 2;
}

}  // namespace phenoarm::devices
