// A pipelined stream over one Detector, built on a oneTBB flow graph, and a latest-frame grabber
// for live cameras:
//
//   next() -> limiter (max_in_flight) -> resize -+-> A conspicuity --+
//                                                +-> B bins ---------+-> join -> finish: B's
//                                                +-> C motion -------+   back-projection, D-G
//                                                                        -> deliver()
//
// Every node is serial, so each step sees the frames in order and results come out in frame
// order, while different steps of different frames run at once: A, B and C of frame t+1 (or
// t+2) beside D-G of frame t, and A of frame t+2 beside C of frame t+1. The caller's thread works
// in the graph too, so two threads really overlap the two halves. Without drops the results are
// identical to Detector::process() on the same frames.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include <trailswarm/detector.hpp>

namespace trailswarm {

// Fills the frame and returns true, or returns false at the end of the input.
using NextFrame = std::function<bool(cv::Mat& bgr)>;
// Receives each result, in frame order, with its frame; both are valid only during the call
// (the detector's debug maps too).
using ResultCallback = std::function<void(const FrameResult&, const cv::Mat& frame)>;

struct StreamOptions {
  int max_in_flight = 3;  // frames between input and delivery; 2 or more for any overlap
};

// Runs the detector over every frame next() gives, pipelined; returns the frames processed.
// An exception from next(), the detector (e.g. InputError) or the callback stops the stream
// and is rethrown here.
int run_stream(Detector& detector, const NextFrame& next, const ResultCallback& deliver,
               const StreamOptions& options = {});

// Latest-frame semantics for live cameras: a thread grabs frames as fast as the camera gives
// them and keeps only the newest; next() hands it over, waiting for a fresh one if needed.
// Frames overwritten before anyone took them are counted as dropped.
class LatestFrameGrabber {
 public:
  explicit LatestFrameGrabber(NextFrame grab);
  ~LatestFrameGrabber();  // stops the grabbing thread
  LatestFrameGrabber(const LatestFrameGrabber&) = delete;
  LatestFrameGrabber& operator=(const LatestFrameGrabber&) = delete;

  bool next(cv::Mat& bgr);  // false once the camera has ended and the last frame was taken
  int dropped() const { return dropped_; }
  int grabbed() const { return grabbed_; }

 private:
  void grab_loop();

  NextFrame grab_;
  std::mutex mutex_;
  std::condition_variable fresh_;
  cv::Mat latest_, grabbing_;
  bool have_frame_ = false, ended_ = false, stopping_ = false;
  std::exception_ptr error_;
  std::atomic<int> dropped_ = 0, grabbed_ = 0;
  std::thread thread_;
};

}  // namespace trailswarm
