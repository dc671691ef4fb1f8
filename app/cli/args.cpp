// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/args.h"

#include <algorithm>
#include <charconv>
#include <iostream>
#include <sstream>

namespace phenoarm::app {

core::Result<Args> Args::parse(int argc, char** argv, int first, const std::vector<std::string>& valued,
                               const std::vector<std::string>& switches) {
  Args args;
  auto known = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      args.positional_.push_back(arg);
      continue;
    }
    const std::string name = arg.substr(2);
    if (known(switches, name)) {
      args.values_[name] = "";
    } else if (known(valued, name)) {
      if (i + 1 >= argc) {
        return core::makeError(core::ErrorCode::InvalidInput, "option " + arg + " needs a value");
      }
      args.values_[name] = argv[++i];
    } else {
      return core::makeError(core::ErrorCode::InvalidInput, "unknown option " + arg + " (see --help)");
    }
  }
  return args;
}

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

core::Result<long long> Args::integer(const std::string& name, long long fallback, long long min,
                                      long long max) const {
  auto text = value(name);
  if (!text) return fallback;
  long long v = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (ec != std::errc() || ptr != end || v < min || v > max) {
    return core::makeError(core::ErrorCode::InvalidInput, "--" + name + " must be an integer from " +
                                                              std::to_string(min) + " to " +
                                                              std::to_string(max) + ", got '" + *text + "'");
  }
  return v;
}

core::Result<double> Args::number(const std::string& name, double fallback, double lo, double hi) const {
  auto text = value(name);
  if (!text) return fallback;
  try {
    std::size_t used = 0;
    const double v = std::stod(*text, &used);
    if (used == text->size() && v >= lo && v <= hi) return v;
  } catch (const std::exception&) {
  }
  std::ostringstream m;
  m << "--" << name << " takes a number in " << lo << " .. " << hi << ", not \"" << *text << "\"";
  return core::makeError(core::ErrorCode::InvalidInput, m.str());
}

std::optional<Args> parseCommandArgs(int argc, char** argv, const char* command, const char* usage,
                                     const std::vector<std::string>& valued,
                                     const std::vector<std::string>& switches, int& exit_code) {
  std::vector<std::string> with_help = switches;
  with_help.push_back("help");
  auto args = Args::parse(argc, argv, 2, valued, with_help);
  if (!args) {
    std::cerr << "phenoarm-cli " << command << ": " << args.error().message << "\n" << usage;
    exit_code = 2;
    return std::nullopt;
  }
  if (args->has("help")) {
    std::cout << usage;
    exit_code = 0;
    return std::nullopt;
  }
  return std::move(*args);
}

}  // namespace phenoarm::app
