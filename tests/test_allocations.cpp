// Steady-state heap allocations per frame, every malloc-family call on any thread counted
// (tests/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/detector.hpp"
#include "tests/allocation_counter.hpp"
#include "tests/scratch_path.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

using allocation_counter::allocations_in;

// Allocations per frame in each half of process(), after a warm-up.
struct PerFrame {
  double prepare = 0, finish = 0;
};
PerFrame allocations_per_frame(const Config& config) {
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 60});
  std::vector<cv::Mat> frames;
  for (int i = 0; i < sequence.size(); ++i) frames.push_back(sequence.frame(i).bgr);
  Detector detector(config);
  DetectorAccess::Stages& stages = DetectorAccess::stages(detector);
  PreparedFrame prepared;
  for (int i = 0; i < 30; ++i) {
    stages.prepare(frames[i], prepared);
    stages.finish(prepared);
  }
  PerFrame counts;
  for (int i = 30; i < 60; ++i) {
    counts.prepare += allocations_in([&] { stages.prepare(frames[i], prepared); });
    counts.finish += allocations_in([&] { stages.finish(prepared); });
  }
  return {counts.prepare / 30, counts.finish / 30};
}

const char* name(Model model) {
  return model == Model::kBase ? "base" : "adaptive";
}

TEST(Allocations, TheCounterSeesMallocNewAndOpenCvBuffers) {
  if (!allocation_counter::kCountsAllocations) GTEST_SKIP() << "the sanitizer owns malloc";
  static int* volatile sink;  // (volatile: a new/delete pair may otherwise be elided)
  EXPECT_EQ(allocations_in([] {
              sink = new int(1);
              delete sink;
            }),
            1);
  EXPECT_GE(allocations_in([] { cv::Mat m(100, 100, CV_32F); }), 1);
}

// Every stage, A to G, with motion estimation on and off: nothing at all.
TEST(Allocations, PrepareAndFinishAllocateNothingInSteadyState) {
  if (!allocation_counter::kCountsAllocations) GTEST_SKIP() << "the sanitizer owns malloc";
  for (Model model : {Model::kAdaptive, Model::kBase})
    for (bool motion : {true, false}) {
      Config config;
      config.model = model;
      config.motion.enabled = motion;
      const PerFrame counts = allocations_per_frame(config);
      EXPECT_EQ(counts.prepare, 0.0) << name(model) << (motion ? "" : ", motion off");
      EXPECT_EQ(counts.finish, 0.0) << name(model) << (motion ? "" : ", motion off");
    }
}

// The same when the result holds fewer masks or none (output.masks): the published masks are
// headers of the stages' own, released and taken again without an allocation.
TEST(Allocations, NothingEitherWithFewerMasks) {
  if (!allocation_counter::kCountsAllocations) GTEST_SKIP() << "the sanitizer owns malloc";
  for (const auto& [masks, what] :
       {std::pair{OutputMasks::kMap, "map"}, {OutputMasks::kNone, "none"}}) {
    Config config;
    config.output.masks = masks;
    const PerFrame counts = allocations_per_frame(config);
    EXPECT_EQ(counts.prepare, 0.0) << what;
    EXPECT_EQ(counts.finish, 0.0) << what;
  }
}

// The same with the ego vehicle masked, by bottom rows and by an image (a hood with a slanted
// edge), for both models and, adaptive, both back-projections: each stage's maps are cleared on
// the vehicle.
TEST(Allocations, NothingEitherWithAnEgoMask) {
  if (!allocation_counter::kCountsAllocations) GTEST_SKIP() << "the sanitizer owns malloc";
  cv::Mat hood = cv::Mat::zeros(480, 640, CV_8U);
  const std::vector<cv::Point> outline = {{0, 479}, {0, 430}, {320, 400}, {639, 440}, {639, 479}};
  cv::fillPoly(hood, std::vector{outline}, 255);
  const testing_scratch::ScratchFile scratch("allocations_hood.png");
  const std::string file = scratch.string();
  ASSERT_TRUE(cv::imwrite(file, hood));
  for (const auto& [model, backprojection] :
       {std::pair{Model::kAdaptive, Backprojection::kReference},
        std::pair{Model::kAdaptive, Backprojection::kRatio},
        std::pair{Model::kBase, Backprojection::kReference}})
    for (bool image : {false, true}) {
      Config config;
      config.model = model;
      config.appearance.backprojection = backprojection;
      config.frame.ego_mask = image ? file : "";
      config.frame.ego_bottom = image ? 0.0f : 0.15f;
      const PerFrame counts = allocations_per_frame(config);
      const std::string what = std::string(name(model)) +
                               (backprojection == Backprojection::kRatio ? ", ratio" : "") +
                               (image ? ", mask image" : ", ego_bottom");
      EXPECT_EQ(counts.prepare, 0.0) << what;
      EXPECT_EQ(counts.finish, 0.0) << what;
    }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace trailswarm
