// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Runs scripts/ols_reference.py (statsmodels' ols + anova_lm typ=2) on a data table, for the
// effect-test tests. Header-only test support.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace phenoarm::testing {

/// The interpreter that has Debian's python3-statsmodels: $PHENOARM_STATSMODELS_PYTHON when set
/// (also a way to check the skip path), else /usr/bin/python3 (a pyenv or venv python3 earlier
/// on PATH usually lacks it), else python3 from PATH.
inline std::string statsmodelsPython() {
  if (const char* env = std::getenv("PHENOARM_STATSMODELS_PYTHON")) return env;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

/// True when `statsmodelsPython() -c "import statsmodels.formula.api"` works.
inline bool statsmodelsAvailable() {
  const std::string cmd =
      statsmodelsPython() + " -c 'import statsmodels.formula.api' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// scripts/ols_reference.py, found from this header's own path in the source tree.
inline std::filesystem::path olsReferenceScript() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "scripts" /
         "ols_reference.py";
}

/// A named column of the table handed to the script.
struct ReferenceColumn {
  std::string name;
  std::vector<double> values;
};

/// Writes `response` and `terms` as a CSV in `dir` (17 significant digits, so statsmodels sees
/// the same doubles), fits `[log](response) ~ terms...` and returns the script's JSON, or
/// nullopt with `error` set when it fails.
inline std::optional<nlohmann::json> runStatsmodelsOls(const std::filesystem::path& dir,
                                                       const ReferenceColumn& response,
                                                       const std::vector<ReferenceColumn>& terms,
                                                       bool log, std::string& error,
                                                       double alpha = 0.05) {
  const auto csv = dir / "ols_data.csv";
  {
    std::ofstream out(csv);
    out.precision(17);
    out << response.name;
    for (const auto& t : terms) out << "," << t.name;
    out << "\n";
    for (std::size_t i = 0; i < response.values.size(); ++i) {
      out << response.values[i];
      for (const auto& t : terms) out << "," << t.values[i];
      out << "\n";
    }
  }
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << statsmodelsPython() << " " << olsReferenceScript() << " " << csv << " --response "
      << response.name << " --alpha " << alpha << " --terms";
  for (const auto& t : terms) cmd << " " << t.name;
  if (log) cmd << " --log";
  const auto json_path = dir / "ols_reference.json";
  cmd << " > " << json_path << " 2> " << (dir / "ols_reference.err");
  if (std::system(cmd.str().c_str()) != 0) {
    std::ifstream err(dir / "ols_reference.err");
    error = "ols_reference.py failed: " + std::string(std::istreambuf_iterator<char>(err), {});
    return std::nullopt;
  }
  std::ifstream in(json_path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    error = std::string("ols_reference.py printed bad JSON: ") + e.what();
    return std::nullopt;
  }
}

}  // namespace phenoarm::testing
