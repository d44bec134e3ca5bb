// The profiling instruments: trace events from the detector, and `trailswarm bench`'s JSON.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/trace.hpp"
#include "pipeline/detector.hpp"
#include "tests/scratch_path.hpp"
#include "tests/test_cli_runner.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

using testing_cli::cli;
using testing_cli::CliResult;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Trace, OneSpanPerStagePerFrame) {
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 3});
  Trace trace;
  Detector detector{Config{}};
  DetectorAccess::stages(detector).set_trace(&trace);
  for (int i = 0; i < 3; ++i) detector.process(sequence.frame(i).bgr);
  EXPECT_EQ(trace.size(), 30u);  // 3 prepare + 7 finish spans per frame
  const std::string path = testing_scratch::scratch_path("trailswarm_trace.json").string();
  trace.write_json(path);
  const nlohmann::json json = nlohmann::json::parse(read_file(path));
  EXPECT_EQ(json["displayTimeUnit"], "ms");
  const nlohmann::json& events = json["traceEvents"];
  ASSERT_EQ(events.size(), 30u);
  std::map<std::string, int> per_stage, per_frame;
  for (const nlohmann::json& e : events) {
    EXPECT_EQ(e["ph"], "X");
    EXPECT_GE(e["dur"].get<double>(), 0.0);
    ++per_stage[e["name"].get<std::string>()];
    ++per_frame[std::to_string(e["args"]["frame"].get<int>())];
  }
  for (const char* stage : {"A conspicuity", "C motion", "D swarm", "T trail", "E field", "F blob"})
    EXPECT_EQ(per_stage[stage], 3) << stage;
  EXPECT_EQ(per_frame["2"], 10);
  EXPECT_FALSE(
      std::filesystem::exists(std::filesystem::path(path).replace_extension(".partial.json")));
  std::filesystem::remove(path);
}

TEST(BenchCommand, WritesTheDocumentedJson) {
  const std::string path = testing_scratch::scratch_path("trailswarm_bench.json").string();
  for (const char* mode : {"sync", "pipelined"}) {
    const std::string command = std::string(TRAILSWARM_CLI) +
                                " bench --frames 30 --threads 2 --mode " + mode + " --json " +
                                path + " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const nlohmann::json json = nlohmann::json::parse(read_file(path));
    for (const char* key : {"latency_ms_p50", "latency_ms_p99", "floor_ms", "frame_over_floor"})
      EXPECT_GT(json[key].get<double>(), 0.0) << mode << ": " << key << "\n" << json;
    EXPECT_GT(json["fps"].get<double>(), 0.0);
    EXPECT_EQ(json["stages_ms"].size(), 8u);
    EXPECT_GT(json["stages_ms"]["trail"].get<double>(), 0.0);
    EXPECT_GT(json["stages_ms"]["swarm"].get<double>(), 0.0);
    EXPECT_EQ(json["threads"], 2);
    EXPECT_EQ(json["frames"], 30);
    EXPECT_EQ(json["mode"], mode);
    EXPECT_EQ(json["masks"], "none");  // what a robot needs, by default
    EXPECT_EQ(json["input"], "demo");
  }
  const std::string with_masks = std::string(TRAILSWARM_CLI) +
                                 " bench --frames 3 --mode sync --masks input --json " + path +
                                 " > /dev/null";
  ASSERT_EQ(std::system(with_masks.c_str()), 0) << with_masks;
  EXPECT_EQ(nlohmann::json::parse(read_file(path))["masks"], "input");
  const std::string unknown = std::string(TRAILSWARM_CLI) + " bench --masks all > /dev/null 2>&1";
  EXPECT_NE(std::system(unknown.c_str()), 0);
  std::filesystem::remove(path);
  const std::string bad = std::string(TRAILSWARM_CLI) + " bench --mode warp > /dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

// --streams N: N cameras, each --frames frames from its own start frame; the totals and each
// stream's figures in the JSON; N outside [1, 16] is refused naming the option.
TEST(BenchCommand, StreamsProcessTheirFramesEach) {
  const std::string path = testing_scratch::scratch_path("trailswarm_bench_streams.json").string();
  for (const char* mode : {"sync", "pipelined"}) {
    const CliResult run = cli(std::string("bench --frames 12 --threads 2 --streams 3 --mode ") +
                              mode + " --json " + path);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json json = nlohmann::json::parse(read_file(path));
    EXPECT_EQ(json["streams"], 3) << mode;
    EXPECT_EQ(json["frames"], 36) << mode;
    ASSERT_EQ(json["per_stream"].size(), 3u) << mode;
    const int distinct = json["distinct_frames"];
    double per_stream_fps = 0;
    for (int s = 0; s < 3; ++s) {
      const nlohmann::json& stream = json["per_stream"][s];
      EXPECT_EQ(stream["frames"], 12) << mode << " stream " << s;
      EXPECT_EQ(stream["first_frame"], s * distinct / 3) << mode << " stream " << s;
      EXPECT_GT(stream["latency_ms_p99"].get<double>(), 0.0) << mode << " stream " << s;
      EXPECT_GE(stream["latency_ms_p99"].get<double>(), stream["latency_ms_p50"].get<double>());
      per_stream_fps += stream["fps"].get<double>();
    }
    // Each stream's rate counts to its last result, the total's to the last of all.
    EXPECT_GE(per_stream_fps, json["fps"].get<double>() * (1 - 1e-9)) << mode;
  }
  for (const char* bad : {"0", "17", "two", "-1"}) {
    const CliResult run = cli(std::string("bench --frames 2 --streams ") + bad);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_NE(run.output.find("--streams: expects an integer in [1, 16]"), std::string::npos)
        << run.output;
  }
  std::filesystem::remove(path);
}

// The input's name goes into the JSON as it is: a tab, a quote, a control character and a
// non-ASCII letter come back unchanged.
TEST(BenchCommand, EscapesTheInputName) {
  const std::filesystem::path dir =
      testing_scratch::scratch_path("trailswarm_bench_in\t\"\x01\xc3\xbc");
  std::filesystem::create_directories(dir);
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 2});
  for (int i = 0; i < 2; ++i)
    cv::imwrite((dir / (std::to_string(i) + ".png")).string(), sequence.frame(i).bgr);
  const std::string path = testing_scratch::scratch_path("trailswarm_bench_escape.json").string();
  const std::string command = std::string(TRAILSWARM_CLI) + " bench --frames 2 --input '" +
                              dir.string() + "' --json " + path + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string text = read_file(path);
  EXPECT_NE(text.find("\\t\\\"\\u0001\xc3\xbc"), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text)["input"], dir.string());
  std::filesystem::remove_all(dir);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace trailswarm
