// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"

namespace phenoarm::app {

/// Command-line arguments of one subcommand: `--name value` options, `--flag` switches, and
/// positional arguments, validated against the names the subcommand knows.
class Args {
 public:
  /// Parses argv[first..argc). `valued` lists options that take a value, `switches` those
  /// that do not. Unknown options and a missing value are errors that name the option.
  static core::Result<Args> parse(int argc, char** argv, int first, const std::vector<std::string>& valued,
                                  const std::vector<std::string>& switches);

  std::optional<std::string> value(const std::string& name) const;
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const std::vector<std::string>& positional() const { return positional_; }

  /// The option as an integer in [min, max]; `fallback` when absent.
  core::Result<long long> integer(const std::string& name, long long fallback, long long min,
                                  long long max) const;
  /// The option as a number in [lo, hi]; `fallback` when absent.
  core::Result<double> number(const std::string& name, double fallback, double lo, double hi) const;

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

/// Parses a subcommand's arguments (see Args::parse). On --help prints `usage` to stdout and
/// sets `exit_code` to 0; on a bad argument prints the problem and `usage` to stderr and sets
/// it to 2. Returns the arguments only when the command should run.
std::optional<Args> parseCommandArgs(int argc, char** argv, const char* command, const char* usage,
                                     const std::vector<std::string>& valued,
                                     const std::vector<std::string>& switches, int& exit_code);

}  // namespace phenoarm::app
