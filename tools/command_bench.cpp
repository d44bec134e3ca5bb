// `trailswarm bench`: throughput and latency of the whole engine on an input decoded into
// memory first (decoding is not timed), cycled until N frames are processed, with the frame
// floor (OpenCV BGR->HSV plus a 5-level Gaussian pyramid of the same frame) measured in the
// same run as the yardstick.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <trailswarm/threads.hpp>

#include "core/staged_file.hpp"
#include "core/trace.hpp"
#include "kernels/simd.hpp"
#include "pipeline/detector.hpp"
#include "pipeline/streams.hpp"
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

constexpr int kMaxStreams = 16;

struct BenchArguments {
  std::string input = "demo", mode = "pipelined", masks = "none", json, trace;
  int frames = 1000, threads = 0, in_flight = 3, streams = 1;
  ConfigOptions config;
};

constexpr std::pair<const char*, double StageTimes::*> kStages[] = {
    {"conspicuity", &StageTimes::conspicuity},
    {"appearance", &StageTimes::appearance},
    {"motion", &StageTimes::motion},
    {"swarm", &StageTimes::swarm},
    {"trail", &StageTimes::trail},
    {"field", &StageTimes::field},
    {"output", &StageTimes::output},
    {"learning", &StageTimes::learning}};

// What one stream (camera) measured: each frame's latency and stage times, and when its last
// result came.
struct StreamRecord {
  explicit StreamRecord(int frames) : stages(std::size(kStages)) {
    latency.reserve(frames);
    for (auto& s : stages) s.reserve(frames);
  }
  void add(const FrameResult& r) {
    latency.push_back(r.times.total);
    for (std::size_t s = 0; s < std::size(kStages); ++s)
      stages[s].push_back(r.times.*kStages[s].second);
    last = Clock::now();
  }
  std::vector<double> latency;
  std::vector<std::vector<double>> stages;
  Clock::time_point last;
};

int bench(const BenchArguments& o) {
  const std::string& input = o.input;
  const std::string& mode = o.mode;
  const int frames = o.frames, threads = o.threads, in_flight = o.in_flight, streams = o.streams;
  Config config = o.config.load();
  for (const auto& [name, masks] : kMasks)
    if (o.masks == name) config.output.masks = masks;
  const ThreadLimit limit(threads);

  const std::vector<cv::Mat> decoded = decode(input, 240);
  const cv::Size processing(config.frame.processing_width, config.frame.processing_height);
  const double floor_ms = frame_floor_ms(decoded.front(), processing);

  // Stream s starts at frame s D / N of the D decoded frames, so that the cameras are not in
  // step; each cycles through all of them.
  std::vector<Detector> detectors;
  std::vector<StreamRecord> records;
  std::vector<std::size_t> first_frame;
  for (int s = 0; s < streams; ++s) {
    detectors.emplace_back(config);
    records.emplace_back(frames);
    first_frame.push_back(s * decoded.size() / streams);
  }
  auto frame = [&](int stream, int i) -> const cv::Mat& {
    return decoded[(first_frame[stream] + i) % decoded.size()];
  };
  Trace trace(static_cast<std::size_t>(frames) * 12 + 16);
  if (!o.trace.empty()) DetectorAccess::stages(detectors.front()).set_trace(&trace);

  const auto start = Clock::now();
  if (mode == "sync") {
    auto process = [&](int s, int i) { records[s].add(detectors[s].process(frame(s, i))); };
    for (int i = 0; i < frames; ++i) {
      if (streams == 1) {
        process(0, i);
        continue;
      }
      // One frame of every stream side by side; isolated, so that a thread waiting inside one
      // frame's parallel stages does not take up another whole frame (its latency would count it).
      tbb::parallel_for(0, streams,
                        [&](int s) { tbb::this_task_arena::isolate([&] { process(s, i); }); });
    }
  } else {
    std::vector<int> next(streams, 0);
    std::vector<StreamEnds> ends;
    for (int s = 0; s < streams; ++s)
      ends.push_back({&detectors[s],
                      [&, s](cv::Mat& bgr) {
                        if (next[s] >= frames) return false;
                        bgr = frame(s, next[s]++);
                        return true;
                      },
                      [&, s](const FrameResult& r, const cv::Mat&) { records[s].add(r); }});
    run_streams(ends, {.max_in_flight = in_flight});
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!o.trace.empty()) trace.write_json(o.trace);

  std::vector<double> latency;
  std::vector<std::vector<double>> stages(std::size(kStages));
  nlohmann::json per_stream = nlohmann::json::array();
  for (int s = 0; s < streams; ++s) {
    const StreamRecord& r = records[s];
    latency.insert(latency.end(), r.latency.begin(), r.latency.end());
    for (std::size_t k = 0; k < std::size(kStages); ++k)
      stages[k].insert(stages[k].end(), r.stages[k].begin(), r.stages[k].end());
    per_stream.push_back({{"fps", frames / std::chrono::duration<double>(r.last - start).count()},
                          {"latency_ms_p50", percentile(r.latency, 50)},
                          {"latency_ms_p99", percentile(r.latency, 99)},
                          {"frames", r.latency.size()},
                          {"first_frame", first_frame[s]}});
  }
  const int total_frames = frames * streams;
  nlohmann::json stages_ms = nlohmann::json::object();
  for (std::size_t s = 0; s < std::size(kStages); ++s)
    stages_ms[kStages[s].first] = median(stages[s]);
  const nlohmann::json report = {
      {"fps", total_frames / seconds},
      {"latency_ms_p50", percentile(latency, 50)},
      {"latency_ms_p99", percentile(latency, 99)},
      {"floor_ms", floor_ms},
      {"frame_over_floor", (seconds * 1000.0 / total_frames) / floor_ms},
      {"stages_ms", stages_ms},
      {"threads", threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())},
      {"mode", mode},
      {"masks", o.masks},
      {"in_flight", mode == "sync" ? 1 : in_flight},
      {"frames", total_frames},
      {"streams", streams},
      {"per_stream", per_stream},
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
  add_integer(app, "--frames", o->frames, 1, 100000000, "frames to process (per stream)")
      ->capture_default_str();
  add_threads_option(app, o->threads);
  app.add_option("--mode", o->mode,
                 "sync: Detector::process on the caller's thread; pipelined: the flow-graph "
                 "stream, stages A and C of frame t+1 beside D-G of frame t")
      ->type_name("M")
      ->capture_default_str()
      ->check(CLI::IsMember({"sync", "pipelined"}).description(""));
  add_integer(app, "--in-flight", o->in_flight, 1, 64,
              "frames in flight in pipelined mode (per stream)")
      ->capture_default_str();
  add_integer(app, "--streams", o->streams, 1, kMaxStreams,
              "cameras in one process: N detectors sharing the --threads threads (one TBB "
              "arena), each over the input from its own start (stream s from frame s D / N of "
              "the D decoded frames), N --frames in all; pipelined: every stream's nodes in one "
              "flow graph, each stream within --in-flight frames of the slowest; sync: one frame "
              "of every stream at a time, side by side. fps and "
              "frames are the totals, per_stream has each stream's fps and latency; --trace "
              "records the first stream")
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
