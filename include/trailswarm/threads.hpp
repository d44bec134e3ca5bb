// The one place the thread count is set. oneTBB runs our parallel sections and, in Debian's
// build, OpenCV's too, so a single tbb::global_control bounds both.
#pragma once

#include <memory>

namespace trailswarm {

class ThreadLimit {
 public:
  // threads <= 0 leaves TBB's default (all cores).
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Control;
  std::unique_ptr<Control> control_;
};

}  // namespace trailswarm
