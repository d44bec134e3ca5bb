// The overlay video of `trailswarm run`, encoded on its own thread: the encoder (about as costly
// per frame as the whole detector) works on frame t while the flow graph detects frame t + 1.
#pragma once

#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace trailswarm {

class VideoWriterThread {
 public:
  // Opens the file (MPEG-4 part 2 in an .mp4); throws OutputError when it cannot.
  VideoWriterThread(const std::filesystem::path& file, double fps, cv::Size size);
  ~VideoWriterThread();  // finishes what was queued
  VideoWriterThread(const VideoWriterThread&) = delete;
  VideoWriterThread& operator=(const VideoWriterThread&) = delete;

  // Copies the frame (of the size given) into the queue, waiting while it is full (one caller
  // at a time). Rethrows an error of the encoder.
  void write(const cv::Mat& bgr);
  // Encodes what is queued and closes the file; rethrows an error of the encoder.
  void close();

 private:
  static constexpr int kQueued = 4;  // frames between the detector and the encoder
  void encode_loop();

  cv::VideoWriter writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<cv::Mat> ring_;
  int first_ = 0, count_ = 0;  // the queued frames: ring_[first_ ..], count_ of them
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace trailswarm
