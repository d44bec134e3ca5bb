// What the trailswarm subcommands share. Each command declares its options with CLI11, and that
// one declaration is both the parser and the --help text (usage line, option list, defaults),
// so the two cannot drift apart.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <trailswarm/config.hpp>

#include "tools/run_session.hpp"

namespace trailswarm::cli {

// A wrong command line: reported with the command's usage line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a command does once its command line is parsed, given that line as typed (for reports);
// returns the exit code.
using Action = std::function<int(const std::string& command_line)>;

struct Command {
  const char* name;
  const char* summary;   // what it does, one paragraph
  const char* notes;     // after the options in `trailswarm <name> --help` ("" for none)
  const char* examples;  // lines "  trailswarm <name> ..."
  // Declares the command's options on app, bound to state the returned action owns; the action
  // may read app (it runs while app is alive).
  Action (*declare)(CLI::App& app);
};

// Every command, in the order `trailswarm --help` lists them (tools/commands.cpp).
const std::vector<Command>& commands();

// `trailswarm --help`: every command with its usage line and summary.
std::string overview(const std::vector<Command>& commands);
// `trailswarm <name> --help`.
std::string help(const Command& command);
// Parses argv[2..] for the command and runs it. A wrong command line (the parser's errors and
// the action's UsageError) prints the message and the usage line to stderr and returns 2.
int run(const Command& command, int argc, char** argv);

// An integer option; the parser rejects values outside [lo, hi] with
// "--name expects an integer in [lo, hi], got 'x'".
CLI::Option* add_integer(CLI::App& app, const std::string& name, int& value, int lo, int hi,
                         const std::string& description);
// --config F and --seed N.
struct ConfigOptions {
  std::string file;
  int seed = 0;
  CLI::Option* seed_option = nullptr;
  // The file (or the defaults) with --seed applied, validated.
  Config load() const;
};
void add_config_options(CLI::App& app, ConfigOptions& options);
// --threads N (0 when absent: all cores).
void add_threads_option(CLI::App& app, int& threads);
// --trace F.json: Chrome trace events of the run (empty when absent).
void add_trace_option(CLI::App& app, std::string& file);

// The options of run and demo: outputs, configuration, ego mask and threads.
struct SessionOptions {
  std::string out, jsonl, snapshot, ego_mask;
  int max_frames = -1, snapshot_width = 0, threads = 0;
  bool no_video = false, mosaic = false, force = false;
  ConfigOptions config;
  CLI::Option* ego_mask_option = nullptr;
  // The run's options; throws UsageError for what the parser cannot check.
  RunOptions run_options() const;
  // The configuration with --ego-mask applied (the Detector reads and checks the file).
  Config load_config() const;
};
void add_session_options(CLI::App& app, SessionOptions& options);
// The notes of run's and demo's --help: how the outputs are written.
extern const char* const kSessionNotes;

Action declare_run(CLI::App& app);
Action declare_demo(CLI::App& app);
Action declare_config(CLI::App& app);
Action declare_bench(CLI::App& app);
Action declare_eval(CLI::App& app);

}  // namespace trailswarm::cli
