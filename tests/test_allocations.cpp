// Steady-state allocation count per frame, measured with a counting global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "pipeline/detector.hpp"
#include "tools/demo_sequence.hpp"

namespace {
std::atomic<long> allocations = 0;
}

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace trailswarm {
namespace {

// Allocations per frame in each half of process(), after a warm-up.
struct PerFrame {
  double prepare = 0, finish = 0;
};
PerFrame allocations_per_frame(const Config& config) {
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 60});
  std::vector<cv::Mat> frames;
  for (int i = 0; i < sequence.size(); ++i) frames.push_back(sequence.frame(i).bgr);
  Detector detector(config);
  PreparedFrame prepared;
  for (int i = 0; i < 30; ++i) {
    detector.prepare(frames[i], prepared);
    detector.finish(prepared);
  }
  PerFrame counts;
  for (int i = 30; i < 60; ++i) {
    long before = allocations.load();
    detector.prepare(frames[i], prepared);
    counts.prepare += allocations.load() - before;
    before = allocations.load();
    detector.finish(prepared);
    counts.finish += allocations.load() - before;
  }
  return {counts.prepare / 30, counts.finish / 30};
}

// Stages B (look-up) and C (warp) to G: the swarm, the field, the blob and learning.
TEST(Allocations, FinishAllocatesNothingInSteadyState) {
  for (Model model : {Model::kAdaptive, Model::kBase}) {
    Config config;
    config.model = model;
    EXPECT_EQ(allocations_per_frame(config).finish, 0.0) << (model == Model::kBase ? "base" : "adaptive");
  }
}

// Not yet zero: cv::resize and cv::pyrDown in stage A allocate their parallel bodies and row
// buffers, and the feature tracker of stage C its point vectors. Guard against growth.
TEST(Allocations, PrepareAllocationsAreBoundedAndReported) {
  Config no_motion;
  no_motion.motion.enabled = false;
  const PerFrame without = allocations_per_frame(no_motion), with = allocations_per_frame(Config{});
  std::cout << "prepare() allocations per frame: " << without.prepare << " without motion, "
            << with.prepare << " with motion estimation\n";
  EXPECT_LT(without.prepare, 80.0);
  EXPECT_LT(with.prepare, 800.0);
}

}  // namespace
}  // namespace trailswarm
