// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "calibration/calibration_store.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli calibration-init --out FILE\n"
    "  Writes a calibration file (phenoarm.calibration/1) holding the dimension-method\n"
    "  mountings from the thesis's bracket drawings (ToF, DSLR; gripper identity). Edit it\n"
    "  for your brackets, or replace its entries by hand-eye results; `acquire --calibration`\n"
    "  records it in every session.\n";

}  // namespace

int runCalibrationInitCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "calibration-init", kUsage, {"out"}, {}, exit_code);
  if (!args) return exit_code;
  auto out = args->value("out");
  if (!out) {
    std::cerr << "phenoarm-cli calibration-init: --out FILE is required\n" << kUsage;
    return 2;
  }
  if (auto st = calib::writeCalibrationFile(*out, calib::dimensionMethodDefaults()); !st) {
    std::cerr << "phenoarm-cli calibration-init: " << st.error().message << "\n";
    return 1;
  }
  std::cout << *out << "\n";
  return 0;
}

}  // namespace phenoarm::app
