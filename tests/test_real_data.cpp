// On real trail images: YCOR stills (each repeated as a 30-frame static sequence) and the six
// ORFD frames. Skips with a message when the data are absent; CI has them.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "pipeline/detector.hpp"
#include "tests/test_data.hpp"
#include "tools/frame_source.hpp"
#include "tools/success_metric.hpp"

namespace trailswarm {
namespace {

namespace fs = std::filesystem;

// A dozen stills spread evenly over the YCOR training split: every 80th image folder, skipping
// images with under 1% trail (not counted by the protocol).
std::vector<fs::path> ycor_dozen() {
  std::vector<fs::path> all;
  for (const auto& entry : fs::directory_iterator(testing_data::data_dir() / "ycor/train"))
    all.push_back(entry.path());
  std::sort(all.begin(), all.end());
  std::vector<fs::path> chosen;
  for (std::size_t i = 0; i < all.size() && chosen.size() < 12; i += 80) {
    const cv::Mat trail =
        testing_data::ycor_trail_mask(cv::imread((all[i] / "labels.png").string()));
    if (cv::countNonZero(trail) >= 0.01 * trail.total()) chosen.push_back(all[i]);
  }
  return chosen;
}

TEST(RealData, YcorStaticStillsBlobInsideTrailOnAClearMajorityOfFrames) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const std::vector<fs::path> stills = ycor_dozen();
  ASSERT_EQ(stills.size(), 12u);
  SuccessTally tally;
  for (const fs::path& still : stills) {
    const cv::Mat image = cv::imread((still / "rgb.jpg").string());
    const cv::Mat trail =
        testing_data::ycor_trail_mask(cv::imread((still / "labels.png").string()));
    ASSERT_FALSE(image.empty()) << still;
    Detector detector{Config{}};
    SuccessTally per_still;
    for (int frame = 0; frame < 30; ++frame) {
      const FrameResult& r = detector.process(image);
      const FrameScore score = score_frame(r.mask_input, r.found, trail);
      tally.add(score, r.found);
      per_still.add(score, r.found);
    }
    std::cout << still.filename().string() << ": " << per_still.successes << "/30\n";
  }
  std::cout << "YCOR static, 12 stills x 30 frames: " << tally.rate_percent() << "% success\n";
  EXPECT_EQ(tally.counted, 360);
  EXPECT_GE(tally.rate_percent(), 60.0);
}

TEST(RealData, OrfdSequenceRunsWithMotionEstimatedAndStableOutput) {
  TRAILSWARM_REQUIRE_DATA("orfd_sequence");
  auto source = FrameSource::open((testing_data::data_dir() / "orfd_sequence").string());
  Detector detector{Config{}};
  cv::Mat frame;
  int frames = 0, motion_ok = 0;
  while (source->next(frame)) {
    const FrameResult& r = detector.process(frame);
    EXPECT_EQ(r.mask_input.size(), frame.size());
    EXPECT_TRUE(std::isfinite(r.max_activation));
    motion_ok += r.motion_ok;
    ++frames;
  }
  EXPECT_EQ(frames, 6);
  EXPECT_GE(motion_ok, 5) << "homography estimation failed on a real forward-camera sequence";
}

}  // namespace
}  // namespace trailswarm
