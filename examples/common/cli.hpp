// Command-line conventions shared by every example binary:
//   --help, --seed N, --out DIR (default results/<example>/), --quick (1-2 min), --smoke (~20 s,
//   what ctest runs); the default is the full protocol. Examples add their own options.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace motiongen::examples {

enum class RunMode { kFull, kQuick, kSmoke };

inline const char* to_string(RunMode m) {
  return m == RunMode::kFull ? "full" : m == RunMode::kQuick ? "quick" : "smoke";
}

struct Options {
  RunMode mode = RunMode::kFull;
  std::uint64_t seed = 1;
  std::filesystem::path out;
  std::map<std::string, std::string> extra;  // --name value options the example declared

  /// n_full, n_quick or n_smoke depending on the mode.
  template <class T>
  T pick(T full, T quick, T smoke) const {
    return mode == RunMode::kFull ? full : mode == RunMode::kQuick ? quick : smoke;
  }
};

struct ExtraOption {
  std::string name;  // without the leading dashes
  std::string help;
  std::string default_value;
};

/// Parses argv; prints help and exits 0 on --help, exits 2 with a message on a bad argument.
inline Options parse_options(int argc, char** argv, const std::string& example, const std::string& description,
                             const std::vector<ExtraOption>& extras = {}) {
  Options o;
  o.out = std::filesystem::path("results") / example;
  for (const auto& e : extras) o.extra[e.name] = e.default_value;
  auto usage = [&](std::ostream& os) {
    os << "usage: " << example << " [--quick | --smoke] [--seed N] [--out DIR]";
    for (const auto& e : extras) os << " [--" << e.name << " VALUE]";
    os << "\n\n" << description << "\n\n"
       << "  --quick      a 1-2 minute run (what the README uses)\n"
       << "  --smoke      a ~20 s run checking that everything works (what ctest runs)\n"
       << "               (default: the full protocol)\n"
       << "  --seed N     seed of every random draw (default 1)\n"
       << "  --out DIR    output folder for summary.json, CSV and plots (default results/" << example << "/)\n";
    for (const auto& e : extras)
      os << "  --" << e.name << " VALUE  " << e.help << (e.default_value.empty() ? "" : " (default " + e.default_value + ")")
         << "\n";
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << example << ": " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::exit(0);
    } else if (a == "--quick") {
      o.mode = RunMode::kQuick;
    } else if (a == "--smoke") {
      o.mode = RunMode::kSmoke;
    } else if (a == "--seed") {
      const std::string v = value();
      char* end = nullptr;
      o.seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0') {
        std::cerr << example << ": --seed needs a non-negative integer, got '" << v << "'\n";
        std::exit(2);
      }
    } else if (a == "--out") {
      o.out = value();
    } else if (a.rfind("--", 0) == 0 && o.extra.count(a.substr(2))) {
      o.extra[a.substr(2)] = value();
    } else {
      std::cerr << example << ": unknown argument '" << a << "'\n\n";
      usage(std::cerr);
      std::exit(2);
    }
  }
  std::filesystem::create_directories(o.out);
  return o;
}

}  // namespace motiongen::examples
