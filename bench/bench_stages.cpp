// Stage and end-to-end benchmarks. Run: build/bench/trailswarm_bench --benchmark_filter=...
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "pipeline/detector.hpp"
#include "pipeline/reference_swarm.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

const demo::DemoSequence& sequence() {
  static const demo::DemoSequence s(demo::DemoOptions{.frames = 60});
  return s;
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

void BM_Conspicuity(benchmark::State& state) {
  Config config;
  ConspicuityStage stage(config);
  cv::Mat frame = sequence().frame(0).bgr, ci, cc;
  for (auto _ : state) stage.compute(frame, ci, cc);
}
BENCHMARK(BM_Conspicuity)->Unit(benchmark::kMillisecond);

template <bool kReference>
void BM_Swarm(benchmark::State& state) {
  Config config;
  Detector& d = warmed_detector();
  const DebugMaps maps = d.debug_maps();
  const SwarmFrame frame{{view(maps.conspicuity_intensity), view(maps.conspicuity_colour)},
                         view(maps.backprojection),
                         40};
  cv::Mat start = maps.field * config.swarm.lambda;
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

void BM_Field(benchmark::State& state) {
  Config config;
  NeuralField field(config, 160, 120);
  const cv::Mat s = warmed_detector().debug_maps().saliency.clone();
  for (auto _ : state) field.update(s);
}
BENCHMARK(BM_Field)->Unit(benchmark::kMillisecond);

void BM_EndToEnd(benchmark::State& state) {
  Detector detector{Config{}};
  int i = 0;
  for (auto _ : state) detector.process(sequence().frame(i++ % sequence().size()).bgr);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndToEnd)->Unit(benchmark::kMillisecond);

// The yardstick: OpenCV BGR->HSV plus a 5-level Gaussian pyramid of the same frame.
void BM_FrameFloor(benchmark::State& state) {
  const cv::Mat frame = sequence().frame(0).bgr;
  cv::Mat hsv;
  std::vector<cv::Mat> pyramid;
  for (auto _ : state) {
    cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
    cv::buildPyramid(frame, pyramid, 4);
  }
}
BENCHMARK(BM_FrameFloor)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trailswarm

BENCHMARK_MAIN();
