// The pipelined stream: same results as the synchronous call, in order, at any thread count and
// depth; the latest-frame grabber drops stale frames and counts them.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <trailswarm/stream.hpp>
#include <trailswarm/threads.hpp>

#include "tools/demo_sequence.hpp"
#include "tools/frame_rows.hpp"

namespace trailswarm {
namespace {

const demo::DemoSequence& sequence() {
  static const demo::DemoSequence s(demo::DemoOptions{.frames = 40});
  return s;
}

std::vector<std::string> sync_rows() {
  Detector detector{Config{}};
  std::vector<std::string> rows;
  for (int i = 0; i < sequence().size(); ++i)
    rows.push_back(without_timing(csv_row(detector.process(sequence().frame(i).bgr))));
  return rows;
}

// A source over the demo frames.
NextFrame demo_frames(int& index, int count) {
  return [&index, count](cv::Mat& bgr) {
    if (index >= count) return false;
    bgr = sequence().frame(index++).bgr;
    return true;
  };
}

TEST(Stream, PipelinedResultsEqualSynchronousResultsAtAnyDepthAndThreadCount) {
  const auto expected = sync_rows();
  for (int in_flight : {1, 2, 3, 5}) {
    for (int threads : {1, 2}) {
      const ThreadLimit limit(threads);
      Detector detector{Config{}};
      std::vector<std::string> rows;
      int index = 0;
      const int frames = run_stream(
          detector, demo_frames(index, sequence().size()),
          [&](const FrameResult& r, const cv::Mat&) { rows.push_back(without_timing(csv_row(r))); },
          {.max_in_flight = in_flight});
      EXPECT_EQ(frames, sequence().size());
      EXPECT_EQ(rows, expected) << "in flight " << in_flight << ", threads " << threads;
    }
  }
}

TEST(Stream, NeverHoldsMoreThanMaxInFlightFrames) {
  Detector detector{Config{}};
  int index = 0;
  std::atomic<int> delivered = 0;  // read by the input node, written by the delivery node
  const NextFrame source = demo_frames(index, 12);
  run_stream(
      detector,
      [&](cv::Mat& bgr) {
        EXPECT_LE(index - delivered.load(), 2 + 1)
            << "input ran ahead of the limiter";  // +1 buffered
        return source(bgr);
      },
      [&](const FrameResult& r, const cv::Mat&) { EXPECT_EQ(r.frame_index, delivered++); },
      {.max_in_flight = 2});
  EXPECT_EQ(delivered.load(), 12);
}

TEST(Stream, ErrorsStopTheStreamAndAreRethrown) {
  Detector detector{Config{}};
  int delivered = 0, calls = 0;
  auto source = [&](cv::Mat& bgr) {
    bgr = ++calls == 3 ? cv::Mat(10, 10, CV_8UC1) : sequence().frame(0).bgr;
    return calls < 50;
  };
  EXPECT_THROW(
      run_stream(detector, source, [&](const FrameResult&, const cv::Mat&) { ++delivered; }),
      InputError);
  EXPECT_LT(calls, 50);
  EXPECT_LE(delivered, 2);
}

TEST(LatestFrameGrabber, SlowConsumerGetsTheNewestFramesAndDropsAreCounted) {
  int produced = 0;
  LatestFrameGrabber grabber([&](cv::Mat& bgr) {
    if (produced >= 60) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a 500 Hz camera
    bgr = cv::Mat(4, 4, CV_8UC3, cv::Scalar(produced++ % 256, 0, 0));
    return true;
  });
  std::vector<int> seen;
  cv::Mat frame;
  while (grabber.next(frame)) {
    seen.push_back(frame.at<cv::Vec3b>(0, 0)[0]);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a 100 Hz consumer
  }
  EXPECT_EQ(grabber.grabbed(), 60);
  EXPECT_GT(grabber.dropped(), 0);
  EXPECT_EQ(static_cast<int>(seen.size()) + grabber.dropped(), 60);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
}

}  // namespace
}  // namespace trailswarm
