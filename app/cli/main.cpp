// SPDX-License-Identifier: GPL-3.0-or-later
// phenoarm-cli: the headless front end (no Qt Widgets, no VTK).
#include <cstring>
#include <iostream>

#include "app/cli/commands.h"
#include "core/freed_memory_reuse.h"

namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli COMMAND [OPTIONS]\n"
    "commands:\n"
    "  simulate   write simulated scan sessions with ground truth\n"
    "  acquire    drive the arm through the views and record a session (melfa-sim or a controller)\n"
    "  run        acquire a session as `acquire` does, then process it\n"
    "  calibration-init  write a calibration file with the thesis's dimension-method mountings\n"
    "  calibrate  hand-eye calibration of the DSLR or the ToF camera: board views through the arm\n"
    "  process    run the 3D pipeline on sessions and write their results\n"
    "  export     write the tidy trait table (CSV) of processed sessions\n"
    "  db         record sessions in the trait database (import) and export tables from it\n"
    "  stats      batch statistics and the infection effect test of an exported trait table\n"
    "  evaluate   compare results with the truth of simulated sessions\n"
    "  simulate-leaves  write a labelled folder of simulated DSLR leaf images\n"
    "  train      train the leaf diagnosis (texture + naive Bayes) from a labelled image folder\n"
    "             or from imaged sessions labelled by ELISA\n"
    "  image-leaves  DSLR images of the top leaves of a processed session (for the diagnosis)\n"
    "  diagnose   call leaf images and plants healthy or infected with a trained model\n"
    "  evaluate-diagnosis  compare per-plant diagnosis calls with ELISA OD405 results\n"
    "  probe      bring the gripper to a leaf centre of a processed session (approach along the normal)\n"
    "Run 'phenoarm-cli COMMAND --help' for the options of a command.\n";

}  // namespace

int main(int argc, char** argv) {
  phenoarm::core::keepFreedMemoryForReuse();
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "--version") {
    std::cout << "phenoarm " << PHENOARM_VERSION << "\n";
    return 0;
  }
  if (command == "simulate") return phenoarm::app::runSimulateCommand(argc, argv);
  if (command == "acquire") return phenoarm::app::runAcquireCommand(argc, argv);
  if (command == "run") return phenoarm::app::runRunCommand(argc, argv);
  if (command == "calibration-init") return phenoarm::app::runCalibrationInitCommand(argc, argv);
  if (command == "calibrate") return phenoarm::app::runCalibrateCommand(argc, argv);
  if (command == "process") return phenoarm::app::runProcessCommand(argc, argv);
  if (command == "export") return phenoarm::app::runExportCommand(argc, argv);
  if (command == "db") return phenoarm::app::runDbCommand(argc, argv);
  if (command == "stats") return phenoarm::app::runStatsCommand(argc, argv);
  if (command == "evaluate") return phenoarm::app::runEvaluateCommand(argc, argv);
  if (command == "simulate-leaves") return phenoarm::app::runSimulateLeavesCommand(argc, argv);
  if (command == "train") return phenoarm::app::runTrainCommand(argc, argv);
  if (command == "image-leaves") return phenoarm::app::runImageLeavesCommand(argc, argv);
  if (command == "diagnose") return phenoarm::app::runDiagnoseCommand(argc, argv);
  if (command == "evaluate-diagnosis")
    return phenoarm::app::runEvaluateDiagnosisCommand(argc, argv);
  if (command == "probe") return phenoarm::app::runProbeCommand(argc, argv);
  std::cerr << "phenoarm-cli: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
