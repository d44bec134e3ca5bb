#include "tools/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace trailswarm {
namespace {

std::string duration_text(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

}  // namespace

Progress::Progress(bool enabled, int total)
    : enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1), total_(total) {}

void Progress::update(int frames) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_ && (elapsed - last_draw_ >= 0.1 || frames == total_)) {
    last_draw_ = elapsed;
    std::cerr << "\r" << text(frames, elapsed) << "\x1b[K" << std::flush;
    drawn_ = true;
  } else if (!tty_ && frames % 25 == 0) {
    std::cerr << "trailswarm: " << text(frames, elapsed) << "\n";
  }
}

void Progress::finish() {
  if (drawn_) std::cerr << "\n";
}

std::string Progress::text(int frames, double elapsed) const {
  const double fps = frames / std::max(elapsed, 1e-9);
  char buffer[160];
  if (total_ <= 0) {
    std::snprintf(buffer, sizeof buffer, "frame %d, %.1f frames/s", frames, fps);
    return buffer;
  }
  const double done = std::min(1.0, static_cast<double>(frames) / total_);
  std::string bar;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(done * kWidth);
    bar = "[" + std::string(kWidth, '.') + "] ";
    std::fill_n(bar.begin() + 1, filled, '#');
  }
  std::snprintf(buffer, sizeof buffer, "frame %d/%d (%.0f%%), %.1f frames/s, ETA %s", frames,
                total_, 100 * done, fps,
                duration_text(std::max(0, total_ - frames) / std::max(fps, 1e-9)).c_str());
  return bar + buffer;
}

}  // namespace trailswarm
