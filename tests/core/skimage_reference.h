// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Runs scripts/glcm_reference.py (scikit-image) on a level image, for the GLCM and Haralick
// tests and the diagnosis bench. Header-only test support.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/glcm.h"
#include "core/image8.h"

namespace phenoarm::testing {

/// The interpreter that has Debian's python3-skimage: $PHENOARM_SKIMAGE_PYTHON when set (also
/// a way to check the skip path), else /usr/bin/python3 (a pyenv or venv python3 earlier on
/// PATH usually lacks it), else python3 from PATH.
inline std::string skimagePython() {
  if (const char* env = std::getenv("PHENOARM_SKIMAGE_PYTHON")) return env;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

/// True when `skimagePython() -c "import skimage.feature"` works.
inline bool skimageAvailable() {
  const std::string cmd = skimagePython() + " -c 'import skimage.feature' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// scripts/glcm_reference.py, found from this header's own path in the source tree.
inline std::filesystem::path glcmReferenceScript() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "scripts" /
         "glcm_reference.py";
}

/// Writes `levels` as the script's text format, runs it and returns its JSON, or nullopt
/// (with `error` set) when it fails.
inline std::optional<nlohmann::json> runSkimageReference(const std::filesystem::path& dir,
                                                         const core::Image8& levels,
                                                         const core::GlcmParams& params,
                                                         std::string& error, int repeat = 0,
                                                         bool with_matrix = true) {
  const auto txt = dir / "levels.txt";
  {
    std::ofstream out(txt);
    for (int y = 0; y < levels.height; ++y) {
      for (int x = 0; x < levels.width; ++x)
        out << int(levels.at(x, y)) << (x + 1 < levels.width ? ' ' : '\n');
    }
  }
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << skimagePython() << " " << glcmReferenceScript() << " " << txt << " --levels "
      << params.levels << " --distances";
  for (int d : params.distances) cmd << " " << d;
  cmd << " --angles";
  for (double a : params.angles_rad) cmd << " " << a;
  if (repeat > 0) cmd << " --repeat " << repeat;
  if (!with_matrix) cmd << " --no-matrix";
  const auto json_path = dir / "reference.json";
  cmd << " > " << json_path << " 2> " << (dir / "reference.err");
  if (std::system(cmd.str().c_str()) != 0) {
    std::ifstream err(dir / "reference.err");
    error = "glcm_reference.py failed: " + std::string(std::istreambuf_iterator<char>(err), {});
    return std::nullopt;
  }
  std::ifstream in(json_path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    error = std::string("glcm_reference.py printed bad JSON: ") + e.what();
    return std::nullopt;
  }
}

}  // namespace phenoarm::testing
