// `trailswarm run`, `demo` and `config`.
#include <cstdio>
#include <iostream>

#include "core/threads.hpp"
#include "pipeline/detector.hpp"
#include "tools/cli.hpp"
#include "tools/demo_sequence.hpp"
#include "tools/evaluation.hpp"
#include "tools/run_session.hpp"

namespace trailswarm::cli {
namespace {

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

}  // namespace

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

}  // namespace trailswarm::cli
