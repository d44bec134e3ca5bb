// The `trailswarm` command line: dispatches to the subcommands.
#include <iostream>
#include <string>
#include <utility>

#include "tools/cli.hpp"

namespace {

constexpr const char* kUsage = R"(usage: trailswarm <command> [options]

commands:
  run     --input <video file | image folder | camera:N> --out <dir>
          [--config F] [--seed N] [--threads N] [--max-frames N] [--no-video] [--force]
          Detects the trail in every frame; writes <dir>/frames.csv and <dir>/overlay.mp4.
  demo    --out <dir> [--frames N] [--config F] [--seed N] [--threads N] [--no-video] [--force]
          Generates the embedded procedural trail sequence, runs on it as `run` does and
          prints the success rate against its ground truth (after a 20-frame warm-up).
  config  --dump [--config F] [--seed N]
          Prints the configuration (defaults, or F merged over them) as commented YAML.

examples:
  trailswarm demo --out out/demo
  trailswarm run --input ../shared/data/orfd_sequence --out out/orfd --no-video
  trailswarm config --dump > my.yaml && trailswarm run --input walk.mp4 --out out/walk --config my.yaml
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace trailswarm::cli;
  const std::pair<const char*, Command> commands[] = {
      {"run", command_run}, {"demo", command_demo}, {"config", command_config}};
  const std::string name = argc > 1 ? argv[1] : "";
  try {
    if (name == "--help" || name == "-h" || name == "help") {
      std::cout << kUsage;
      return 0;
    }
    for (const auto& [command, run] : commands)
      if (name == command) return run(argc, argv);
    throw UsageError(name.empty() ? "no command given" : "unknown command '" + name + "'");
  } catch (const UsageError& e) {
    std::cerr << "trailswarm: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "trailswarm: error: " << e.what() << "\n";
    return 1;
  }
}
