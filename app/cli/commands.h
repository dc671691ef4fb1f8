// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>

namespace phenoarm::app {

/// `phenoarm-cli simulate --count N --seed S --out DIR [--stage V2..V5]`; returns the exit code.
int runSimulateCommand(int argc, char** argv);

/// `phenoarm-cli process [--jobs J] [--method thesis|robust] SESSION_DIR...`.
int runProcessCommand(int argc, char** argv);

/// `phenoarm-cli export --csv OUT.csv SESSION_DIR...`.
int runExportCommand(int argc, char** argv);

/// `phenoarm-cli db import|export ...`: the SQLite trait database (core/trait_store.h).
int runDbCommand(int argc, char** argv);

/// `phenoarm-cli stats --csv TRAITS.csv [--labels ELISA.csv] [--trait NAME]`: batch statistics
/// and the infection effect test of an exported trait table.
int runStatsCommand(int argc, char** argv);

/// `phenoarm-cli evaluate SESSION_DIR...`: accuracy against truth/.
int runEvaluateCommand(int argc, char** argv);

/// `phenoarm-cli acquire --arm HOST:PORT [--plant-id ID] [--out DIR] [--views N] ...`:
/// drives the arm through the planned views and writes one session.
int runAcquireCommand(int argc, char** argv);

/// The acquire command's work: parses its options (`command` names it in messages), drives
/// the arm and records a session, whose folder is stored in `session` on success (exit 0).
int acquireFromCommandLine(int argc, char** argv, const char* command, std::filesystem::path& session);

int runRunCommand(int argc, char** argv);

int runCalibrationInitCommand(int argc, char** argv);

/// `phenoarm-cli calibrate dslr|tof --arm HOST:PORT --out FILE ...`: DSLR or ToF hand-eye calibration.
int runCalibrateCommand(int argc, char** argv);

/// `phenoarm-cli train --images DIR | --sessions SESSION_DIR... --labels ELISA.csv|truth
/// --out MODEL.json ...`: trains the leaf diagnosis.
int runTrainCommand(int argc, char** argv);

/// `phenoarm-cli diagnose --model MODEL.json IMAGE_DIR_OR_SESSION...`: per leaf and per plant
/// calls; for a session folder also its traits.json diagnosis block.
int runDiagnoseCommand(int argc, char** argv);

/// `phenoarm-cli evaluate-diagnosis --elisa ELISA.csv [--model MODEL.json] SESSION_DIR...`:
/// per-plant diagnosis calls against ELISA OD405 results (confusion matrix, accuracy).
int runEvaluateDiagnosisCommand(int argc, char** argv);

/// `phenoarm-cli image-leaves SESSION_DIR --arm HOST:PORT [--leaves N] ...`: DSLR images of
/// the top leaves of a processed session, for the diagnosis.
int runImageLeavesCommand(int argc, char** argv);

/// `phenoarm-cli simulate-leaves --out DIR ...`: a labelled folder of simulated leaf images.
int runSimulateLeavesCommand(int argc, char** argv);

/// `phenoarm-cli probe SESSION_DIR --leaf N --arm HOST:PORT ...`: the gripper to a leaf centre.
int runProbeCommand(int argc, char** argv);

}  // namespace phenoarm::app
