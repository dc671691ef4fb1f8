// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>

#include "app/cli/commands.h"
#include "core/pipeline.h"

namespace phenoarm::app {

// Acquire, then process with the default pipeline parameters. A failed processing leaves the
// recorded session as it is (raw data is never touched), so it can be reprocessed later.
int runRunCommand(int argc, char** argv) {
  std::filesystem::path session;
  const int code = acquireFromCommandLine(argc, argv, "run", session);
  if (code != 0 || session.empty()) return code;  // failed, or --plan-only
  core::NullProgress quiet;
  auto traits = core::processSession(session, core::PipelineParams{}, quiet);
  if (!traits) {
    std::cerr << "phenoarm-cli run: the session was recorded in " << session.string()
              << " but processing failed: " << traits.error().message
              << "; run 'phenoarm-cli process' on it after fixing the cause\n";
    return 1;
  }
  std::cerr << "phenoarm-cli run: " << traits->traits.leaf_count << " leaves, " << traits->traits.warnings.size()
            << " warnings\n";
  std::cout << session.string() << "\n";
  return 0;
}

}  // namespace phenoarm::app
