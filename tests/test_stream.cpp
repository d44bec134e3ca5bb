// The pipelined stream: same results as the synchronous call, in order, at any thread count and
// depth; the latest-frame grabber drops stale frames and counts them.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <thread>

#include <trailswarm/stream.hpp>
#include <trailswarm/threads.hpp>

#include "pipeline/streams.hpp"
#include "tests/scratch_path.hpp"
#include "tools/demo_sequence.hpp"
#include "tools/frame_rows.hpp"
#include "tools/video_writer.hpp"

namespace trailswarm {
namespace {

const demo::DemoSequence& sequence() {
  static const demo::DemoSequence s(demo::DemoOptions{.frames = 40});
  return s;
}

// Detector::process over the demo frames first .. first + count - 1.
std::vector<std::string> sync_rows(int first = 0, int count = sequence().size()) {
  Detector detector{Config{}};
  std::vector<std::string> rows;
  for (int i = first; i < first + count; ++i)
    rows.push_back(without_timing(csv_row(detector.process(sequence().frame(i).bgr))));
  return rows;
}

// A source over the demo frames first .. first + count - 1; index counts the frames given.
NextFrame demo_frames(int& index, int count, int first = 0) {
  return [&index, count, first](cv::Mat& bgr) {
    if (index >= count) return false;
    bgr = sequence().frame(first + index++).bgr;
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

// Several streams in one graph, each over its own frames (one ending early, which must not hold
// up the others): each gets the results of its own detector alone, whatever the thread count.
TEST(Stream, SeveralStreamsEachGetTheirOwnSynchronousResults) {
  constexpr int kStreams = 3, kOffset = 10;
  const std::vector<int> frames = {20, 6, 20};
  std::vector<std::vector<std::string>> expected;
  for (int s = 0; s < kStreams; ++s) expected.push_back(sync_rows(s * kOffset, frames[s]));
  ASSERT_NE(expected[0], expected[2]);  // a stream given another's results would be seen
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    std::vector<Detector> detectors;
    std::vector<std::vector<std::string>> rows(kStreams);
    std::vector<int> index(kStreams, 0);
    for (int s = 0; s < kStreams; ++s) detectors.emplace_back(Config{});
    std::vector<StreamEnds> ends;
    for (int s = 0; s < kStreams; ++s)
      ends.push_back({&detectors[s], demo_frames(index[s], frames[s], s * kOffset),
                      [&rows, s](const FrameResult& r, const cv::Mat&) {
                        rows[s].push_back(without_timing(csv_row(r)));
                      }});
    EXPECT_EQ(run_streams(ends, {.max_in_flight = 2}), frames);
    for (int s = 0; s < kStreams; ++s)
      EXPECT_EQ(rows[s], expected[s]) << "stream " << s << ", threads " << threads;
  }
}

// No stream runs ahead: when a stream delivers its frame k, every other has delivered at least
// k + 1 - max_in_flight (the scheduler left alone would keep to one stream).
TEST(Stream, SeveralStreamsKeepWithinMaxInFlightFramesOfEachOther) {
  constexpr int kStreams = 3, kFrames = 15, kInFlight = 2;
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    std::vector<Detector> detectors;
    std::array<std::atomic<int>, kStreams> delivered{};
    std::vector<int> index(kStreams, 0);
    std::vector<StreamEnds> ends;
    for (int s = 0; s < kStreams; ++s) detectors.emplace_back(Config{});
    for (int s = 0; s < kStreams; ++s)
      ends.push_back({&detectors[s], demo_frames(index[s], kFrames),
                      [&, s](const FrameResult& r, const cv::Mat&) {
                        for (int other = 0; other < kStreams; ++other)
                          EXPECT_GE(delivered[other].load(), r.frame_index + 1 - kInFlight)
                              << "stream " << s << " ran ahead of " << other << ", threads "
                              << threads;
                        ++delivered[s];
                      }});
    run_streams(ends, {.max_in_flight = kInFlight});
    for (const auto& d : delivered) EXPECT_EQ(d.load(), kFrames);
  }
}

TEST(Stream, AnErrorInOneOfSeveralStreamsStopsThemAllAndIsRethrown) {
  Detector failing{Config{}}, healthy{Config{}};
  int calls = 0, index = 0;
  const NextFrame good_frames = demo_frames(index, sequence().size());
  const std::vector<StreamEnds> ends = {
      {&failing,
       [&](cv::Mat& bgr) {
         if (++calls == 3) throw std::runtime_error("camera lost");
         bgr = sequence().frame(0).bgr;
         return true;
       },
       [](const FrameResult&, const cv::Mat&) {}},
      {&healthy, good_frames, [](const FrameResult&, const cv::Mat&) {}}};
  EXPECT_THROW(run_streams(ends), std::runtime_error);
  EXPECT_EQ(calls, 3);
  EXPECT_LT(index, sequence().size());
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

// The overlay video's encoder thread (trailswarm run): every frame written reaches the file, in
// order, whether the writer is closed or only destroyed; a frame is copied when written, so the
// caller may reuse its buffer at once. (Also run under TSan, .ci/robustness.sh.)
TEST(VideoWriterThread, EncodesEveryFrameInOrderAndTheCallerMayReuseItsBuffer) {
  constexpr int kFrames = 30;
  const cv::Size size(96, 64);
  for (const bool explicit_close : {true, false}) {
    SCOPED_TRACE(explicit_close ? "closed" : "destroyed");
    const std::string file = testing_scratch::scratch_path("video_writer_thread").string() + ".mp4";
    {
      VideoWriterThread writer(file, 10, size);
      cv::Mat frame(size, CV_8UC3);
      for (int i = 0; i < kFrames; ++i) {
        frame.setTo(cv::Scalar::all(20 + 7 * i));  // the same buffer, overwritten each frame
        writer.write(frame);
      }
      if (explicit_close) writer.close();
    }
    cv::VideoCapture capture(file);
    ASSERT_TRUE(capture.isOpened());
    cv::Mat frame;
    int read = 0;
    while (capture.read(frame)) {
      EXPECT_NEAR(cv::mean(frame)[1], 20 + 7 * read, 4) << "frame " << read;
      ++read;
    }
    EXPECT_EQ(read, kFrames);
    std::filesystem::remove(file);
  }
}

}  // namespace
}  // namespace trailswarm
