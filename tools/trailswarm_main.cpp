// The `trailswarm` command line: dispatches to the subcommands and prints their help.
#include <iostream>
#include <string>

#include "kernels/simd.hpp"
#include "tools/cli.hpp"

namespace {

using trailswarm::cli::Command;

struct CommandInfo {
  const char* name;
  Command run;
  const char* synopsis;  // options and a one-paragraph description, for `trailswarm --help`
  const char* details;   // option by option, for `trailswarm <command> --help`
  const char* examples;
};

constexpr const char* kRunOutputs =
    R"(  --out DIR          output folder (created): frames.csv and overlay.mp4
  --config F         YAML or JSON configuration merged over the defaults (trailswarm config --dump)
  --seed N           seed of the random streams (overrides the configuration's)
  --threads N        worker threads (default: all cores)
  --jsonl F          also write one JSON object per frame to F (the CSV's values, the
                     homography and the stage times)
  --mosaic           the overlay shows beside the frame the paper's Fig. 1 maps: C^I, C^C,
                     P^I, P^C, F and the saliency S
  --snapshot F.png   write the last frame's overlay (with --mosaic, the mosaic) as an image
  --snapshot-width N scale the snapshot to N pixels wide with 32 levels per channel: a small
                     PNG for documentation
  --no-video         no overlay.mp4
  --force            overwrite existing results (otherwise the run refuses)
  -h, --help         this help

Outputs are written under temporary names (*.partial.*) and renamed when complete. Progress goes
to stderr: a bar with frames/s and ETA on a terminal, a plain line every 25 frames otherwise.
Ctrl-C stops after the current frame with every output complete and valid (exit code 130).
)";

const std::string kRunDetails =
    std::string(
        R"(  --input X          a video file, a folder of images (read in name order) or camera:N
  --max-frames N     stop after N frames
  --trace F.json     Chrome trace events, one span per stage per frame on the thread that ran
                     it (open in Perfetto; docs/profiling.md)
)") +
    kRunOutputs;

const std::string kDemoDetails =
    std::string(R"(  --frames N         length of the generated sequence (default 240)
)") +
    kRunOutputs;

const CommandInfo kCommands[] = {
    {"run", trailswarm::cli::command_run,
     R"(run     --input <video file | image folder | camera:N> --out <dir>
          [--config F] [--seed N] [--threads N] [--max-frames N] [--jsonl F] [--mosaic]
          [--snapshot F.png [--snapshot-width N]] [--trace F.json] [--no-video] [--force]
          Detects the trail in every frame; writes <dir>/frames.csv and <dir>/overlay.mp4.
)",
     kRunDetails.c_str(),
     R"(  trailswarm run --input walk.mp4 --out out/walk
  trailswarm run --input frames/ --out out/f --no-video --jsonl out/f/frames.jsonl
  trailswarm run --input camera:0 --out out/live --max-frames 600 --mosaic
  trailswarm run --input walk.mp4 --out out/walk2 --config my.yaml --seed 3 --threads 2
)"},
    {"demo", trailswarm::cli::command_demo,
     R"(demo    --out <dir> [--frames N] [--config F] [--seed N] [--threads N] [--jsonl F]
          [--mosaic] [--snapshot F.png [--snapshot-width N]] [--no-video] [--force]
          Generates the embedded procedural trail sequence, runs on it as `run` does and
          prints the success rate against its ground truth (after a 20-frame warm-up).
)",
     kDemoDetails.c_str(),
     R"(  trailswarm demo --out out/demo
  trailswarm demo --out out/demo --mosaic --jsonl out/demo/frames.jsonl --force
  trailswarm demo --out out/still --frames 50 --mosaic --no-video --snapshot docs/overlay.png \
                  --snapshot-width 720
)"},
    {"config", trailswarm::cli::command_config,
     R"(config  --dump | --markdown [--config F] [--seed N]
          Prints the configuration (defaults, or F merged over them) as commented YAML, or
          the parameter reference as Markdown (docs/config.md).
)",
     R"(  --dump             every parameter with its value, tag, range and meaning, as YAML that
                     --config reads back
  --markdown         the parameter reference as a Markdown table (what docs/config.md holds)
  --config F         YAML or JSON configuration merged over the defaults
  --seed N           seed of the random streams
  -h, --help         this help
)",
     R"(  trailswarm config --dump > my.yaml
  trailswarm config --dump --config my.yaml --seed 3
  trailswarm config --markdown > docs/config.md
)"},
    {"eval", trailswarm::cli::command_eval,
     R"(eval    --dataset <ycor:DIR | seq:DIR> [--protocol sway|static|runs] [--select SELECTOR]
          [--methods adaptive,base,classic,opencv-sr,opencv-fg,constant,colour-seg] [--runs N] [--seed N]
          [--frames N] [--size WxH] [--config F] [--threads N] [--sweep KEY=V1,V2,...]
          [--json F] [--markdown F] [--frames-csv F] [--plot F.png] [--tradeoff F.png]
          [--gallery DIR] [--ego-mask auto|FILE] [--quiet]
          | --export seq:DIR [--force]
          Scores every method on the dataset's sequences (spec section 9) and prints the
          summary table; --export writes the protocol's sequences instead (docs/results.md).
)",
     "",
     R"(  trailswarm eval --dataset ycor:../shared/data/ycor --select report,stride:8 --json out/sway.json
)"},
    {"bench", trailswarm::cli::command_bench,
     R"(bench   [--input <video | folder | demo>] [--frames N] [--threads N] [--mode sync|pipelined]
          [--in-flight N] [--config F] [--seed N] [--json F] [--trace F.json]
          Decodes the input into memory (not timed), processes N frames cycling through it
          and prints fps, latency percentiles, per-stage medians and the frame floor as JSON.
)",
     R"(  --input X          a video file, an image folder, or demo (default): the embedded sequence
  --frames N         frames to process (default 1000)
  --mode M           sync: Detector::process on the caller's thread; pipelined (default): the
                     flow-graph stream, stages A and C of frame t+1 beside D-G of frame t
  --in-flight N      frames in flight in pipelined mode (default 3)
  --threads N        worker threads (default: all cores)
  --json F           also write the JSON to F
  --trace F.json     Chrome trace events, one span per stage per frame (opens in Perfetto)
  -h, --help         this help
)",
     R"(  trailswarm bench --frames 2000 --mode sync --threads 1 --json out/sync1.json
  trailswarm bench --input ../shared/data/orfd_sequence --frames 2000 --threads 2
  trailswarm bench --frames 300 --trace out/trace.json
)"},
};

void print_usage(std::ostream& out) {
  out << "usage: trailswarm <command> [options]   (trailswarm <command> --help for details)\n\n"
         "commands:\n";
  for (const CommandInfo& c : kCommands) out << "  " << c.synopsis;
  out << "\nexamples:\n"
         "  trailswarm demo --out out/demo\n"
         "  trailswarm run --input ../shared/data/orfd_sequence --out out/orfd --no-video\n"
         "  trailswarm config --dump > my.yaml && trailswarm run --input walk.mp4 --out out/walk "
         "--config my.yaml\n";
}

void print_help(const CommandInfo& c) {
  const std::string synopsis = c.synopsis;  // "name    options...": drop the alignment
  std::cout << "usage: trailswarm " << c.name << " "
            << synopsis.substr(synopsis.find_first_not_of(' ', synopsis.find(' '))) << "\n";
  if (*c.details) std::cout << "options:\n" << c.details << "\n";
  std::cout << "examples:\n" << c.examples;
}

bool asks_for_help(int argc, char** argv) {
  for (int i = 2; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trailswarm::cli;
  const std::string name = argc > 1 ? argv[1] : "";
  try {
    if (name == "--help" || name == "-h" || (name == "help" && argc == 2)) {
      print_usage(std::cout);
      return 0;
    }
    trailswarm::simd::apply_simd_environment();
    const bool help = name == "help";  // trailswarm help <command>
    const std::string target = help ? argv[2] : name;
    for (const CommandInfo& c : kCommands) {
      if (target != c.name) continue;
      if (help || asks_for_help(argc, argv)) {
        print_help(c);
        return 0;
      }
      return c.run(argc, argv);
    }
    throw UsageError(name.empty() ? "no command given" : "unknown command '" + target + "'");
  } catch (const UsageError& e) {
    std::cerr << "trailswarm: " << e.what() << "\n\n";
    print_usage(std::cerr);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "trailswarm: error: " << e.what() << "\n";
    return 1;
  }
}
