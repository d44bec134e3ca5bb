// `trailswarm bench`: throughput and latency of the whole engine on an input decoded into
// memory first (decoding is not timed), cycled until N frames are processed, with the frame
// floor (OpenCV BGR->HSV plus a 5-level Gaussian pyramid of the same frame) measured in the
// same run as the yardstick.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <trailswarm/stream.hpp>
#include <trailswarm/threads.hpp>

#include "core/staged_file.hpp"
#include "core/trace.hpp"
#include "kernels/simd.hpp"
#include "pipeline/detector.hpp"
#include "tools/cli.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm::cli {
namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * v.size()))];
}

std::vector<cv::Mat> decode(const std::string& input, int limit) {
  std::vector<cv::Mat> frames;
  if (input == "demo") {
    const demo::DemoSequence sequence(demo::DemoOptions{.frames = std::min(limit, 120)});
    for (int i = 0; i < sequence.size(); ++i) frames.push_back(sequence.frame(i).bgr);
    return frames;
  }
  auto source = FrameSource::open(input);
  for (cv::Mat frame; static_cast<int>(frames.size()) < limit && source->next(frame);)
    frames.push_back(frame.clone());
  if (frames.empty()) throw SourceError("input '" + input + "' delivered no frames");
  return frames;
}

// Median over repetitions of the yardstick on the first frame at processing size.
double frame_floor_ms(const cv::Mat& frame, cv::Size processing) {
  cv::Mat resized, hsv;
  cv::resize(frame, resized, processing, 0, 0, cv::INTER_AREA);
  std::vector<cv::Mat> pyramid;
  std::vector<double> times;
  for (int i = 0; i < 200; ++i) {
    const auto start = Clock::now();
    cv::cvtColor(resized, hsv, cv::COLOR_BGR2HSV);
    cv::buildPyramid(resized, pyramid, 4);  // levels 0..4
    times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  return median(times);
}

// --masks: what the caller asks for (output.masks), none by default: what a robot steers by
// (centroid, heading, confidence, the trail's outline in input pixels) comes without masks.
constexpr std::pair<const char*, OutputMasks> kMasks[] = {
    {"none", OutputMasks::kNone}, {"map", OutputMasks::kMap}, {"input", OutputMasks::kInput}};

struct BenchArguments {
  std::string input = "demo", mode = "pipelined", masks = "none", json, trace;
  int frames = 1000, threads = 0, in_flight = 3;
  ConfigOptions config;
};

int bench(const BenchArguments& o) {
  const std::string& input = o.input;
  const std::string& mode = o.mode;
  const int frames = o.frames, threads = o.threads, in_flight = o.in_flight;
  Config config = o.config.load();
  for (const auto& [name, masks] : kMasks)
    if (o.masks == name) config.output.masks = masks;
  const ThreadLimit limit(threads);

  const std::vector<cv::Mat> decoded = decode(input, 240);
  const cv::Size processing(config.frame.processing_width, config.frame.processing_height);
  const double floor_ms = frame_floor_ms(decoded.front(), processing);

  Detector detector(config);
  Trace trace(static_cast<std::size_t>(frames) * 12 + 16);
  if (!o.trace.empty()) DetectorAccess::stages(detector).set_trace(&trace);
  static constexpr std::pair<const char*, double StageTimes::*> kStages[] = {
      {"conspicuity", &StageTimes::conspicuity},
      {"appearance", &StageTimes::appearance},
      {"motion", &StageTimes::motion},
      {"swarm", &StageTimes::swarm},
      {"trail", &StageTimes::trail},
      {"field", &StageTimes::field},
      {"output", &StageTimes::output},
      {"learning", &StageTimes::learning}};
  std::vector<double> latency;
  std::vector<std::vector<double>> stages(std::size(kStages));
  latency.reserve(frames);
  for (auto& s : stages) s.reserve(frames);
  auto record = [&](const FrameResult& r, const cv::Mat&) {
    latency.push_back(r.times.total);
    for (std::size_t s = 0; s < std::size(kStages); ++s)
      stages[s].push_back(r.times.*kStages[s].second);
  };
  int next = 0;
  const auto start = Clock::now();
  if (mode == "sync") {
    for (; next < frames; ++next) record(detector.process(decoded[next % decoded.size()]), {});
  } else {
    run_stream(detector,
               [&](cv::Mat& bgr) {
                 if (next >= frames) return false;
                 bgr = decoded[next++ % decoded.size()];
                 return true;
               },
               record, {.max_in_flight = in_flight});
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!o.trace.empty()) trace.write_json(o.trace);

  nlohmann::json stages_ms = nlohmann::json::object();
  for (std::size_t s = 0; s < std::size(kStages); ++s)
    stages_ms[kStages[s].first] = median(stages[s]);
  const nlohmann::json report = {
      {"fps", frames / seconds},
      {"latency_ms_p50", percentile(latency, 50)},
      {"latency_ms_p99", percentile(latency, 99)},
      {"floor_ms", floor_ms},
      {"frame_over_floor", (seconds * 1000.0 / frames) / floor_ms},
      {"stages_ms", stages_ms},
      {"threads", threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())},
      {"mode", mode},
      {"masks", o.masks},
      {"in_flight", mode == "sync" ? 1 : in_flight},
      {"frames", frames},
      {"distinct_frames", decoded.size()},
      {"simd", simd::active_target().name},
      {"input", input}};
  // replace: a file name that is not UTF-8 still gives valid JSON
  const std::string text = report.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::cout << text << "\n";
  if (!o.json.empty()) {
    StagedFile file(o.json);
    std::ofstream out(file.partial());
    out << text << "\n";
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + o.json + "'");
    file.commit();
  }
  return 0;
}

}  // namespace

Action declare_bench(CLI::App& app) {
  auto o = std::make_shared<BenchArguments>();
  app.add_option("--input", o->input,
                 "a video file, an image folder, or demo: the embedded sequence")
      ->type_name("X")
      ->capture_default_str();
  add_integer(app, "--frames", o->frames, 1, 100000000, "frames to process")->capture_default_str();
  add_threads_option(app, o->threads);
  app.add_option("--mode", o->mode,
                 "sync: Detector::process on the caller's thread; pipelined: the flow-graph "
                 "stream, stages A and C of frame t+1 beside D-G of frame t")
      ->type_name("M")
      ->capture_default_str()
      ->check(CLI::IsMember({"sync", "pipelined"}).description(""));
  add_integer(app, "--in-flight", o->in_flight, 1, 64, "frames in flight in pipelined mode")
      ->capture_default_str();
  std::vector<std::string> masks;
  for (const auto& [name, value] : kMasks) masks.push_back(name);
  app.add_option("--masks", o->masks,
                 "the masks each result holds (output.masks, overriding the config): none, as a "
                 "robot needs; map: at map size; input: also scaled to the input, as run's "
                 "overlay needs")
      ->type_name("M")
      ->capture_default_str()
      ->check(CLI::IsMember(masks).description(""));
  add_config_options(app, o->config);
  app.add_option("--json", o->json, "also write the JSON to F")->type_name("F");
  add_trace_option(app, o->trace);
  return [o](const std::string&) { return bench(*o); };
}

}  // namespace trailswarm::cli
