// Degenerate scenes: black, white, uniform, featureless, pure-noise frames, a hard scene cut and a
// long run of motion failures. The engine keeps running, reports motion_ok = 0 and found = 0
// where that is the truth, and finds the trail again within kRecoveryFrames frames once normal
// input resumes (the bound stated in docs/robustness.md).
#include <gtest/gtest.h>

#include <functional>

#include <opencv2/imgproc.hpp>

#include "pipeline/detector.hpp"
#include "tools/demo_sequence.hpp"
#include "tools/success_metric.hpp"

namespace trailswarm {
namespace {

// Normal input resumes at frame 0 of the recovery; the trail must be found, entirely inside the
// ground truth, at one of the frames 0 .. kRecoveryFrames - 1. Measured worst case: frame 6
// (a cold start, 30 degenerate frames, then the demo from its first frame).
constexpr int kRecoveryFrames = 10;
// After a scene turns featureless the field still holds the last trail for a few frames (its
// time constant); measured: 4 frames. found must be 0 from then on.
constexpr int kFieldMemoryFrames = 6;
constexpr int kStreak = 30;  // degenerate frames in a row

const demo::DemoSequence& demo_sequence() {
  static const demo::DemoSequence sequence{demo::DemoOptions{}};
  return sequence;
}

const cv::Size kSize(640, 480);

struct Degenerate {
  const char* name;
  std::function<cv::Mat(int)> frame;  // frame i of the degenerate run
  bool featureless;  // no structure at all (zero conspicuity): no trail may be found
};

std::vector<Degenerate> degenerate_scenes() {
  cv::Mat gradient(kSize, CV_8UC3);  // smooth, no corner anywhere
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x)
      gradient.at<cv::Vec3b>(y, x) =
          cv::Vec3b(x * 255 / (kSize.width - 1), 100, y * 255 / (kSize.height - 1));
  auto constant = [](cv::Mat m) { return [m](int) { return m; }; };
  return {
      {"black", constant(cv::Mat(kSize, CV_8UC3, cv::Scalar::all(0))), true},
      {"white", constant(cv::Mat(kSize, CV_8UC3, cv::Scalar::all(255))), true},
      {"uniform", constant(cv::Mat(kSize, CV_8UC3, cv::Scalar(40, 120, 60))), true},
      // No corners, so motion fails; but a full-range colour gradient has real colour
      // conspicuity, and the max-normalised field may put a blob on its strongest corner.
      {"gradient", constant(gradient), false},
      {"noise",
       [](int i) {  // fresh uniform noise every frame: nothing to track between frames
         cv::Mat noise(kSize, CV_8UC3);
         cv::RNG rng(1000 + i);
         rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
         return noise;
       },
       false},
  };
}

void expect_sane(const FrameResult& r, const Detector& detector) {
  EXPECT_TRUE(std::isfinite(r.max_activation));
  EXPECT_GE(r.max_activation, 0.0f);
  EXPECT_LE(r.max_activation, 1.0f);
  EXPECT_TRUE(cv::checkRange(detector.debug_maps().field));
  EXPECT_TRUE(cv::checkRange(cv::Mat(r.homography)));
  if (r.found) {
    EXPECT_TRUE(std::isfinite(r.centroid_input.x) && std::isfinite(r.centroid_input.y));
    EXPECT_TRUE(std::isfinite(r.orientation_deg));
  }
}

// Feeds the demo from frame `first` on; returns the index (0-based, from resumption) of the first
// frame whose blob lies inside the ground truth, or -1 within `frames` frames.
int frames_to_recover(Detector& detector, const demo::DemoSequence& sequence, int first,
                      int frames = kRecoveryFrames) {
  for (int i = 0; i < frames; ++i) {
    const demo::DemoFrame frame = sequence.frame(first + i);
    const FrameResult& r = detector.process(frame.bgr);
    expect_sane(r, detector);
    if (score_frame(r.mask_input, r.found, frame.trail).success) return i;
  }
  return -1;
}

TEST(RobustnessScenes, DegenerateFramesFromAColdStartReportNoMotionAndNoTrail) {
  for (const Degenerate& scene : degenerate_scenes()) {
    SCOPED_TRACE(scene.name);
    Detector detector{Config{}};
    for (int i = 0; i < 20; ++i) {
      const FrameResult& r = detector.process(scene.frame(i));
      expect_sane(r, detector);
      // frame 0 has no previous frame: the identity, reported as ok
      if (i > 0) {
        EXPECT_FALSE(r.motion_ok) << "frame " << i;
      }
      if (scene.featureless) {
        EXPECT_FALSE(r.found) << "frame " << i;
      }
    }
  }
}

TEST(RobustnessScenes, StreakOfDegenerateFramesThenTrailRecovers) {
  for (const Degenerate& scene : degenerate_scenes()) {
    for (const int warm_up : {0, 60}) {  // a cold start, or a trail already tracked
      SCOPED_TRACE(std::string(scene.name) + ", warm-up " + std::to_string(warm_up));
      Detector detector{Config{}};
      for (int i = 0; i < warm_up; ++i) detector.process(demo_sequence().frame(i).bgr);
      int motion_failures = 0;
      for (int i = 0; i < kStreak; ++i) {
        const FrameResult& r = detector.process(scene.frame(i));
        expect_sane(r, detector);
        motion_failures += !r.motion_ok;
        if (scene.featureless && i >= kFieldMemoryFrames) {
          EXPECT_FALSE(r.found) << "frame " << i;
        }
      }
      // every frame of the streak fails motion estimation (a cold start's first is the identity)
      EXPECT_EQ(motion_failures, warm_up == 0 ? kStreak - 1 : kStreak);
      // A streak with structure may have been taken for a trail and its appearance learned: the
      // trail model keeps that appearance until it has seen no trail for trail.forget_after
      // frames, then looks afresh (docs/robustness.md).
      const int bound = kRecoveryFrames + (scene.featureless ? 0 : Config{}.trail.forget_after);
      const int recovered = frames_to_recover(detector, demo_sequence(), warm_up, bound);
      EXPECT_GE(recovered, 0) << "no trail inside the ground truth within " << bound << " frames";
    }
  }
}

TEST(RobustnessScenes, HardSceneCutRecovers) {
  // The demo world of seed 7, then without warning another world (seed 11), then back.
  const demo::DemoSequence other{demo::DemoOptions{240, kSize, 11}};
  Detector detector{Config{}};
  for (int i = 0; i < 60; ++i) detector.process(demo_sequence().frame(i).bgr);
  EXPECT_GE(frames_to_recover(detector, other, 100), 0);
  for (int i = 0; i < 30; ++i) detector.process(other.frame(110 + i).bgr);
  EXPECT_GE(frames_to_recover(detector, demo_sequence(), 150), 0);
}

}  // namespace
}  // namespace trailswarm
