// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace phenoarm::app {

/// `phenoarm-cli simulate --count N --seed S --out DIR [--stage V2..V5]`; returns the exit code.
int runSimulateCommand(int argc, char** argv);

}  // namespace phenoarm::app
