// The `trailswarm` command line: dispatches to the commands (tools/commands.cpp). Their options
// are declared once, in tools/command_*.cpp (CLI11), and both parse the command line and make
// its --help.
#include <iostream>
#include <string>

#include <trailswarm/version.hpp>

#include "kernels/simd.hpp"
#include "tools/cli.hpp"

int main(int argc, char** argv) {
  using namespace trailswarm::cli;
  const std::string name = argc > 1 ? argv[1] : "";
  try {
    if (name == "--help" || name == "-h" || (name == "help" && argc == 2)) {
      std::cout << overview(commands()) << "\nexamples:\n"
                << "  trailswarm demo --out out/demo\n"
                   "  trailswarm run --input $TRAILSWARM_DATA_DIR/orfd_sequence --out out/orfd "
                   "--no-video   # docs/data.md\n"
                   "  trailswarm config --dump > my.yaml && trailswarm run --input walk.mp4 "
                   "--out out/walk --config my.yaml\n";
      return 0;
    }
    if (name == "--version" || name == "version") {
      if (argc > 2) throw UsageError(name + " takes no arguments");
      std::cout << "trailswarm " << trailswarm::version() << "\n";
      return 0;
    }
    trailswarm::simd::apply_simd_environment();
    const bool help_for = name == "help";  // trailswarm help <command>
    const std::string target = help_for ? argv[2] : name;
    for (const Command& command : commands()) {
      if (target != command.name) continue;
      if (help_for) {
        std::cout << help(command);
        return 0;
      }
      return run(command, argc, argv);
    }
    throw UsageError(name.empty() ? "no command given" : "unknown command '" + target + "'");
  } catch (const UsageError& e) {
    std::cerr << "trailswarm: " << e.what() << "\n\n" << overview(commands());
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "trailswarm: error: " << e.what() << "\n";
    return 1;
  }
}
