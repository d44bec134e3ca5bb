// Steady-state heap allocations per frame. This executable interposes the C allocation
// functions (operator new and cv::fastMalloc end in them), forwarding to glibc's own, and counts
// the calls made on any thread while `counting` is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <iostream>

#include "pipeline/detector.hpp"
#include "tools/demo_sequence.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
std::atomic<bool> counting = false;
std::atomic<long> allocations = 0;
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count_, std::size_t size) {
  count();
  return __libc_calloc(count_, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  void* p = __libc_memalign(alignment, size);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) {
  __libc_free(p);
}
}

namespace trailswarm {
namespace {

// Calls fn with allocation counting on; returns the number of allocations it made.
template <typename Fn>
long allocations_in(const Fn& fn) {
  const long before = allocations.load();
  counting = true;
  fn();
  counting = false;
  return allocations.load() - before;
}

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
    counts.prepare += allocations_in([&] { detector.prepare(frames[i], prepared); });
    counts.finish += allocations_in([&] { detector.finish(prepared); });
  }
  return {counts.prepare / 30, counts.finish / 30};
}

const char* name(Model model) {
  return model == Model::kBase ? "base" : "adaptive";
}

TEST(Allocations, TheCounterSeesMallocNewAndOpenCvBuffers) {
  static int* volatile sink;  // (volatile: a new/delete pair may otherwise be elided)
  EXPECT_EQ(allocations_in([] {
              sink = new int(1);
              delete sink;
            }),
            1);
  EXPECT_GE(allocations_in([] { cv::Mat m(100, 100, CV_32F); }), 1);
}

// Stages A, the frame-only part of B (and C off), and B look-up to G: nothing at all.
TEST(Allocations, PrepareWithoutMotionAndFinishAllocateNothingInSteadyState) {
  for (Model model : {Model::kAdaptive, Model::kBase}) {
    Config config;
    config.model = model;
    config.motion.enabled = false;
    const PerFrame counts = allocations_per_frame(config);
    EXPECT_EQ(counts.prepare, 0.0) << name(model);
    EXPECT_EQ(counts.finish, 0.0) << name(model);
  }
}

// The motion estimator (stage C) is being replaced; guard against growth and report.
TEST(Allocations, PrepareWithMotionIsBoundedAndReported) {
  for (Model model : {Model::kAdaptive, Model::kBase}) {
    Config config;
    config.model = model;
    const PerFrame counts = allocations_per_frame(config);
    std::cout << name(model) << ": prepare() with motion estimation allocates " << counts.prepare
              << " times per frame, finish() " << counts.finish << "\n";
    EXPECT_LT(counts.prepare, 800.0) << name(model);
    EXPECT_EQ(counts.finish, 0.0) << name(model);
  }
}

}  // namespace
}  // namespace trailswarm
