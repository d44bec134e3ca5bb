// The `trailswarm` command line: dispatches to the subcommands.
#include <iostream>
#include <string>
#include <utility>

#include "kernels/simd.hpp"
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
  eval    --dataset <ycor:DIR | seq:DIR> [--protocol sway|static|runs] [--select SELECTOR]
          [--methods adaptive,base,classic,opencv-sr,opencv-fg,prior] [--runs N] [--seed N]
          [--frames N] [--size WxH] [--config F] [--threads N] [--sweep KEY=V1,V2,...]
          [--json F] [--markdown F] [--frames-csv F] [--plot F.png] [--gallery DIR] [--quiet]
          | --export seq:DIR [--force]
          Scores every method on the dataset's sequences (spec section 9) and prints the
          summary table; --export writes the protocol's sequences instead (docs/results.md).

examples:
  trailswarm demo --out out/demo
  trailswarm run --input ../shared/data/orfd_sequence --out out/orfd --no-video
  trailswarm eval --dataset ycor:../shared/data/ycor --select report,stride:8 --json out/sway.json
  trailswarm config --dump > my.yaml && trailswarm run --input walk.mp4 --out out/walk --config my.yaml
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace trailswarm::cli;
  const std::pair<const char*, Command> commands[] = {
      {"run", command_run}, {"demo", command_demo}, {"config", command_config},
      {"eval", command_eval}};
  const std::string name = argc > 1 ? argv[1] : "";
  try {
    if (name == "--help" || name == "-h" || name == "help") {
      std::cout << kUsage;
      return 0;
    }
    trailswarm::simd::apply_simd_environment();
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
