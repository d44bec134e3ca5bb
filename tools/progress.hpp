// A run's progress on stderr, by wall time: on a terminal a bar with frames/s and the time left,
// redrawn in place at most 10 times a second; otherwise a plain line every 25 frames.
#pragma once

#include <chrono>
#include <string>

namespace trailswarm {

class Progress {
 public:
  // total <= 0: unknown length (no bar, no ETA).
  Progress(bool enabled, int total);
  void update(int frames);
  // Ends the bar's line, so what follows starts on a fresh one.
  void finish();

 private:
  std::string text(int frames, double elapsed) const;

  bool enabled_, tty_;
  int total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_draw_ = -1;
  bool drawn_ = false;
};

}  // namespace trailswarm
