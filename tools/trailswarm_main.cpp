// The `trailswarm` command line: run, demo, config.
#include <charconv>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/threads.hpp"
#include "pipeline/detector.hpp"
#include "tools/demo_sequence.hpp"
#include "tools/evaluation.hpp"
#include "tools/run_session.hpp"

namespace {

using namespace trailswarm;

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
  int integer(const std::string& name, int fallback, int lo, int hi) const {
    const auto text = get(name);
    if (!text) return fallback;
    int value = 0;
    const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
    if (ec != std::errc() || end != text->data() + text->size() || value < lo || value > hi)
      throw UsageError(name + " expects an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "], got '" + *text + "'");
    return value;
  }
};

Arguments parse(int argc, char** argv, const std::vector<std::string>& with_value,
                const std::vector<std::string>& switches) {
  Arguments args;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (std::find(with_value.begin(), with_value.end(), a) != with_value.end()) {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      if (args.values.count(a)) throw UsageError(a + " given twice");
      args.values[a] = argv[++i];
    } else if (std::find(switches.begin(), switches.end(), a) != switches.end()) {
      args.flags.push_back(a);
    } else {
      throw UsageError("unknown option '" + a + "' for '" + argv[1] + "'");
    }
  }
  return args;
}

Config load_config(const Arguments& args) {
  Config config = args.get("--config") ? Config::load(*args.get("--config")) : Config{};
  config.seed = args.integer("--seed", config.seed, 0, 2147483647);
  config.validate();
  return config;
}

// The embedded demo as a frame source; the ground truth stays with the sequence.
class DemoSource final : public FrameSource {
 public:
  explicit DemoSource(const demo::DemoSequence& sequence) : sequence_(sequence) {}
  bool next(cv::Mat& bgr) override {
    if (index_ >= sequence_.size()) return false;
    bgr = sequence_.frame(index_++).bgr;
    return true;
  }
  std::string name() const override { return "demo sequence"; }
  double fps() const override { return 15; }
  int frame_count() const override { return sequence_.size(); }

 private:
  const demo::DemoSequence& sequence_;
  int index_ = 0;
};

RunOptions run_options(const Arguments& args) {
  RunOptions options;
  options.out_dir = args.require("--out");
  options.max_frames = args.integer("--max-frames", -1, 1, 100000000);
  options.write_video = !args.has("--no-video");
  options.force = args.has("--force");
  return options;
}

int command_run(int argc, char** argv) {
  const Arguments args =
      parse(argc, argv, {"--input", "--out", "--config", "--seed", "--threads", "--max-frames"},
            {"--no-video", "--force"});
  const std::string input = args.require("--input");
  const RunOptions options = run_options(args);
  const Config config = load_config(args);
  const ThreadLimit threads(args.integer("--threads", 0, 1, 256));
  auto source = FrameSource::open(input);
  Detector detector(config);
  const RunSummary summary = run_session(detector, *source, options);
  std::cerr << "trailswarm: " << summary.frames << " frames in " << summary.seconds << " s ("
            << summary.frames / std::max(1e-9, summary.seconds) << " frames/s); results in "
            << options.out_dir.string() << "\n";
  return 0;
}

int command_demo(int argc, char** argv) {
  const Arguments args = parse(argc, argv, {"--out", "--frames", "--config", "--seed", "--threads"},
                               {"--no-video", "--force"});
  const RunOptions options = run_options(args);
  const Config config = load_config(args);
  const ThreadLimit threads(args.integer("--threads", 0, 1, 256));
  demo::DemoOptions demo_options;
  demo_options.frames = args.integer("--frames", demo_options.frames, 1, 100000);
  const demo::DemoSequence sequence(demo_options);
  DemoSource source(sequence);
  Detector detector(config);
  constexpr int kWarmUp = 20;
  SuccessTally tally;
  run_session(detector, source, options, [&](int index, const cv::Mat&, const FrameResult& r) {
    if (index < kWarmUp) return;
    tally.add(score_frame(r.mask_input, r.found, sequence.frame(index).trail), r.found);
  });
  std::printf("demo: success %.1f%% (%d of %d frames after a %d-frame warm-up); results in %s\n",
              tally.rate_percent(), tally.successes, tally.counted, kWarmUp,
              options.out_dir.string().c_str());
  return 0;
}

int command_config(int argc, char** argv) {
  const Arguments args = parse(argc, argv, {"--config", "--seed"}, {"--dump"});
  if (!args.has("--dump")) throw UsageError("config: nothing to do (did you mean --dump?)");
  std::cout << load_config(args).dump();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  try {
    if (command == "run") return command_run(argc, argv);
    if (command == "demo") return command_demo(argc, argv);
    if (command == "config") return command_config(argc, argv);
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kUsage;
      return 0;
    }
    throw UsageError(command.empty() ? "no command given" : "unknown command '" + command + "'");
  } catch (const UsageError& e) {
    std::cerr << "trailswarm: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "trailswarm: error: " << e.what() << "\n";
    return 1;
  }
}
