// What the trailswarm subcommands share: argument parsing and the usual options.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "tools/run_session.hpp"

namespace trailswarm::cli {

// A wrong command line: reported with the usage text, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::map<std::string, std::string> values;
  std::vector<std::string> flags;

  bool has(const std::string& name) const {
    return values.count(name) || std::find(flags.begin(), flags.end(), name) != flags.end();
  }
  std::optional<std::string> get(const std::string& name) const {
    const auto it = values.find(name);
    return it == values.end() ? std::nullopt : std::optional(it->second);
  }
  std::string require(const std::string& name) const {
    if (auto v = get(name)) return *v;
    throw UsageError("missing required option " + name);
  }
  // The integer value of an option, or fallback when absent; throws UsageError if not in [lo, hi].
  int integer(const std::string& name, int fallback, int lo, int hi) const;
};

// Parses argv[2..]: options that take a value, and switches.
Arguments parse(int argc, char** argv, const std::vector<std::string>& with_value,
                const std::vector<std::string>& switches);

// --config F (defaults otherwise) with --seed N applied, validated.
Config load_config(const Arguments& args);

// --out, --max-frames, --no-video, --mosaic, --jsonl, --snapshot(-width), --force.
RunOptions run_options(const Arguments& args);

// A subcommand: argc/argv as given to main (argv[1] is the command's name).
using Command = int (*)(int argc, char** argv);
int command_run(int argc, char** argv);
int command_demo(int argc, char** argv);
int command_config(int argc, char** argv);
int command_bench(int argc, char** argv);
int command_eval(int argc, char** argv);

}  // namespace trailswarm::cli
