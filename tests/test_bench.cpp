// The profiling instruments: trace events from the detector, and `trailswarm bench`'s JSON.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "pipeline/detector.hpp"
#include "tests/scratch_path.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Trace, OneSpanPerStagePerFrame) {
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 3});
  Trace trace;
  Detector detector{Config{}};
  detector.set_trace(&trace);
  for (int i = 0; i < 3; ++i) detector.process(sequence.frame(i).bgr);
  EXPECT_EQ(trace.size(), 27u);  // 3 prepare + 6 finish spans per frame
  const std::string path = testing_scratch::scratch_path("trailswarm_trace.json").string();
  trace.write_json(path);
  const std::string json = read_file(path);
  EXPECT_EQ(json.rfind("{\"displayTimeUnit\":\"ms\",\"traceEvents\":[", 0), 0u);
  EXPECT_EQ(count(json, "\"ph\":\"X\""), 27);
  for (const char* stage : {"A conspicuity", "C motion", "D swarm", "E field", "F blob"})
    EXPECT_EQ(count(json, std::string("\"name\":\"") + stage + "\""), 3) << stage;
  EXPECT_EQ(count(json, "\"frame\":2}"), 9);
  std::filesystem::remove(path);
}

TEST(BenchCommand, WritesTheDocumentedJson) {
  const std::string path = testing_scratch::scratch_path("trailswarm_bench.json").string();
  for (const char* mode : {"sync", "pipelined"}) {
    const std::string command = std::string(TRAILSWARM_CLI) +
                                " bench --frames 30 --threads 2 --mode " + mode + " --json " +
                                path + " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const std::string json = read_file(path);
    for (const char* key :
         {"\"fps\": ", "\"latency_ms_p50\": ", "\"latency_ms_p99\": ", "\"floor_ms\": ",
          "\"stages_ms\": {", "\"swarm\": ", "\"threads\": 2", "\"frames\": 30"})
      EXPECT_NE(json.find(key), std::string::npos) << mode << ": " << key << "\n" << json;
    EXPECT_NE(json.find(std::string("\"mode\": \"") + mode + "\""), std::string::npos);
    const std::smatch fps = [&] {
      std::smatch m;
      std::regex_search(json, m, std::regex("\"fps\": ([0-9.]+)"));
      return m;
    }();
    ASSERT_EQ(fps.size(), 2u);
    EXPECT_GT(std::stod(fps[1]), 0.0);
  }
  std::filesystem::remove(path);
  const std::string bad = std::string(TRAILSWARM_CLI) + " bench --mode warp > /dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace trailswarm
