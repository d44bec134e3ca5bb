// Stage and end-to-end benchmarks (Google Benchmark). See bench/README.md for how to run them
// and the results table. Sizes are processing-frame sizes; maps are a quarter of them per side.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>
#include <trailswarm/stream.hpp>
#include <trailswarm/threads.hpp>

#include "pipeline/detector.hpp"
#include "pipeline/reference_swarm.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

const demo::DemoSequence& sequence() {
  static const demo::DemoSequence s(demo::DemoOptions{.frames = 60});
  return s;
}

Config config_for(int width, int height) {
  Config config;
  config.frame.processing_width = width;
  config.frame.processing_height = height;
  config.frame.map_width = width / 4;
  config.frame.map_height = height / 4;
  return config;
}

cv::Mat frame_at(int index, cv::Size size) {
  cv::Mat resized;
  cv::resize(sequence().frame(index).bgr, resized, size, 0, 0, cv::INTER_LINEAR);
  return resized;
}

// A detector warmed up on the demo so the field, h_ref and pheromone are in steady state.
Detector& warmed_detector() {
  static Detector detector = [] {
    Detector d{Config{}};
    for (int i = 0; i < 30; ++i) d.process(sequence().frame(i).bgr);
    return d;
  }();
  return detector;
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Args({320, 240})->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);
}

void BM_Conspicuity(benchmark::State& state) {
  const Config config = config_for(state.range(0), state.range(1));
  ConspicuityStage stage(config);
  const cv::Mat frame =
      frame_at(0, {config.frame.processing_width, config.frame.processing_height});
  cv::Mat ci, cc;
  for (auto _ : state) stage.compute(frame, ci, cc);
}
BENCHMARK(BM_Conspicuity)->Apply(sizes);

void BM_Motion(benchmark::State& state) {
  const Config config = config_for(state.range(0), state.range(1));
  MotionEstimator motion(config);
  const cv::Size size(config.frame.processing_width, config.frame.processing_height);
  const cv::Mat a = frame_at(40, size), b = frame_at(41, size);
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(motion.estimate(i++ % 2 ? a : b));
}
BENCHMARK(BM_Motion)->Apply(sizes);

void BM_Field(benchmark::State& state) {
  const Config config = config_for(state.range(0), state.range(1));
  NeuralField field(config, config.frame.map_width, config.frame.map_height);
  cv::Mat s;
  cv::resize(warmed_detector().debug_maps().saliency, s,
             {config.frame.map_width, config.frame.map_height});
  for (auto _ : state) field.update(s);
}
BENCHMARK(BM_Field)->Apply(sizes);

template <bool kReference>
void BM_Swarm(benchmark::State& state) {
  Config config;
  const DebugMaps maps = warmed_detector().debug_maps();
  const SwarmFrame frame{{view(maps.conspicuity_intensity), view(maps.conspicuity_colour)},
                         view(maps.backprojection),
                         40};
  const cv::Mat start = maps.field * config.swarm.lambda;
  std::array<cv::Mat, 2> p = {start.clone(), start.clone()};
  Swarm swarm(config, start.cols, start.rows);
  for (auto _ : state) {
    start.copyTo(p[0]);
    start.copyTo(p[1]);
    if constexpr (kReference)
      reference_swarm(config, frame, {span(p[0]), span(p[1])});
    else
      swarm.run(frame, {span(p[0]), span(p[1])});
  }
}
BENCHMARK(BM_Swarm<false>)->Name("BM_Swarm/production")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Swarm<true>)->Name("BM_Swarm/reference")->Unit(benchmark::kMillisecond);

// The whole engine on the demo frames: sync (Detector::process) or pipelined (run_stream),
// at 1 or 2 threads. One iteration = 60 frames; items/s = frames/s.
void BM_EndToEnd(benchmark::State& state) {
  const bool pipelined = state.range(0) != 0;
  const ThreadLimit limit(static_cast<int>(state.range(1)));
  std::vector<cv::Mat> frames;
  for (int i = 0; i < sequence().size(); ++i) frames.push_back(sequence().frame(i).bgr);
  Detector detector{Config{}};
  for (auto _ : state) {
    if (pipelined) {
      std::size_t next = 0;
      run_stream(
          detector,
          [&](cv::Mat& bgr) {
            if (next == frames.size()) return false;
            bgr = frames[next++];
            return true;
          },
          [](const FrameResult&, const cv::Mat&) {});
    } else {
      for (const cv::Mat& f : frames) benchmark::DoNotOptimize(detector.process(f));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(frames.size()));
}
BENCHMARK(BM_EndToEnd)
    ->ArgNames({"pipelined", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The yardstick: OpenCV BGR->HSV plus a 5-level Gaussian pyramid of the same frame.
void BM_FrameFloor(benchmark::State& state) {
  const cv::Mat frame =
      frame_at(0, {static_cast<int>(state.range(0)), static_cast<int>(state.range(1))});
  cv::Mat hsv;
  std::vector<cv::Mat> pyramid;
  for (auto _ : state) {
    cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
    cv::buildPyramid(frame, pyramid, 4);
  }
}
BENCHMARK(BM_FrameFloor)->Apply(sizes);

}  // namespace
}  // namespace trailswarm

BENCHMARK_MAIN();
