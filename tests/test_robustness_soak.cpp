// Soak: a long pipelined run on the demo sequence (cycled), checking that resident memory stays
// flat and that every frame gets its result, in order. TRAILSWARM_SOAK_FRAMES sets the length
// (default 2,000, what CI runs; the 20,000-frame run of docs/robustness.md is
//   TRAILSWARM_SOAK_FRAMES=20000 build/tests/test_robustness_soak).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>
#include <trailswarm/stream.hpp>
#include <trailswarm/threads.hpp>

#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kAllowedGrowthMiB = 4;
constexpr int kWarmUp = 100;  // frames before the first measurement (buffers, thread pools)

int soak_frames() {
  const char* env = std::getenv("TRAILSWARM_SOAK_FRAMES");
  return env && *env ? std::atoi(env) : 2000;
}

// Resident set size in bytes, from /proc/self/statm (second field, in pages).
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * sysconf(_SC_PAGESIZE);
}

struct Tally {
  int results = 0, found = 0, motion_ok = 0, gaps = 0, non_finite = 0;
  void add(const FrameResult& r, int expected_index) {
    gaps += r.frame_index != expected_index;
    non_finite += !std::isfinite(r.max_activation) || !std::isfinite(r.centroid_input.x);
    found += r.found;
    motion_ok += r.motion_ok;
    ++results;
  }
};

// The pipelined stream (run_stream, every frame delivered) on two threads, over the demo
// sequence cycled; every frame is a new buffer, as from a camera driver.
TEST(Soak, PipelinedStreamMemoryStaysFlatAndNoResultIsDropped) {
  const int frames = soak_frames();
  ASSERT_GT(frames, kWarmUp);
  const demo::DemoSequence sequence{demo::DemoOptions{}};
  const ThreadLimit threads(2);
  Detector detector{Config{}};
  Tally tally;
  // The allocator's footprint moves by a few MiB from frame to frame (frame buffers come and go,
  // more of them at once when the machine is loaded), so a leak is judged on the median resident
  // size of the first and of the last window, which a leak moves and a passing peak does not.
  const int window = std::max(50, (frames - kWarmUp) / 5);
  double start = 0;
  std::vector<double> early, late;
  int pushed = 0;
  const int processed = run_stream(
      detector,
      [&](cv::Mat& bgr) {
        if (pushed == frames) return false;
        bgr = sequence.frame(pushed++ % sequence.size()).bgr;
        return true;
      },
      [&](const FrameResult& r, const cv::Mat&) {
        const int i = tally.results;
        if (i >= kWarmUp && i % 10 == 0) {
          const double rss = resident_bytes();
          if (i == kWarmUp) start = rss;
          if (i < kWarmUp + window) early.push_back(rss);
          if (i >= frames - window) late.push_back(rss);
        }
        tally.add(r, i);
      },
      {.max_in_flight = 3});
  const double end = resident_bytes();
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  ASSERT_FALSE(early.empty());
  ASSERT_FALSE(late.empty());
  const double early_median = median(early), late_median = median(late);
  std::printf(
      "soak: %d frames (pipelined stream, 3 in flight, 2 threads); resident %.1f MiB after %d "
      "frames, %.1f MiB at the end; median %.1f MiB in the first %d frames measured, %.1f MiB "
      "in the last %d (growth %+.2f MiB); %d results, %d found, %d motion ok, %d out of order\n",
      frames, start / kMiB, kWarmUp, end / kMiB, early_median / kMiB, window, late_median / kMiB,
      window, (late_median - early_median) / kMiB, tally.results, tally.found, tally.motion_ok,
      tally.gaps);
  RecordProperty("resident_start_mib", std::to_string(start / kMiB));
  RecordProperty("resident_end_mib", std::to_string(end / kMiB));
  EXPECT_EQ(processed, frames);
  EXPECT_EQ(tally.results, frames);  // no dropped result
  EXPECT_EQ(tally.gaps, 0);          // in frame order, none skipped
  EXPECT_EQ(tally.non_finite, 0);
  EXPECT_GT(tally.found, frames / 2);  // still detecting, not just running
  EXPECT_LT((late_median - early_median) / kMiB, kAllowedGrowthMiB);
}

}  // namespace
}  // namespace trailswarm
