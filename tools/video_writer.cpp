#include "tools/video_writer.hpp"

#include "tools/run_outputs.hpp"

namespace trailswarm {

VideoWriterThread::VideoWriterThread(const std::filesystem::path& file, double fps, cv::Size size)
    : ring_(kQueued) {
  writer_.open(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size);
  if (!writer_.isOpened()) throw OutputError("cannot write video '" + file.string() + "'");
  for (cv::Mat& slot : ring_) slot.create(size, CV_8UC3);
  thread_ = std::thread([this] { encode_loop(); });
}

VideoWriterThread::~VideoWriterThread() {
  try {
    close();
  } catch (...) {  // the run fails already, or close() has reported the error
  }
}

void VideoWriterThread::write(const cv::Mat& bgr) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return count_ < kQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  // The slot is the encoder's only while it is queued: copying outside the lock is safe.
  cv::Mat& slot = ring_[(first_ + count_) % kQueued];
  lock.unlock();
  bgr.copyTo(slot);
  lock.lock();
  ++count_;
  changed_.notify_all();
}

void VideoWriterThread::close() {
  {
    const std::lock_guard lock(mutex_);
    if (closing_) return;
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
  writer_.release();
  if (error_) std::rethrow_exception(error_);
}

void VideoWriterThread::encode_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return count_ > 0 || closing_; });
    if (count_ == 0) return;  // closing, and everything is written
    const cv::Mat& frame = ring_[first_];
    lock.unlock();
    try {
      writer_.write(frame);
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      changed_.notify_all();
      return;
    }
    lock.lock();
    first_ = (first_ + 1) % kQueued;
    --count_;
    changed_.notify_all();
  }
}

}  // namespace trailswarm
