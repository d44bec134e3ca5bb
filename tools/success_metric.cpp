#include "tools/success_metric.hpp"

#include <stdexcept>

namespace trailswarm {

FrameScore score_frame(const cv::Mat& blob, bool found, const cv::Mat& trail,
                       double min_trail_fraction) {
  if (trail.type() != CV_8UC1 || (found && (blob.size() != trail.size() || blob.type() != CV_8UC1)))
    throw std::invalid_argument("score_frame: blob and trail must be CV_8UC1 masks of one size");
  FrameScore score;
  score.counted = cv::countNonZero(trail) >= min_trail_fraction * trail.total();
  if (!found) return score;
  int blob_pixels = 0, inside = 0;
  for (int y = 0; y < blob.rows; ++y) {
    const std::uint8_t* b = blob.ptr<std::uint8_t>(y);
    const std::uint8_t* t = trail.ptr<std::uint8_t>(y);
    for (int x = 0; x < blob.cols; ++x) {
      if (!b[x]) continue;
      ++blob_pixels;
      inside += t[x] != 0;
    }
  }
  score.inside_fraction = blob_pixels ? static_cast<double>(inside) / blob_pixels : 0.0;
  score.success = score.counted && blob_pixels > 0 && inside == blob_pixels;
  return score;
}

void SuccessTally::add(const FrameScore& score, bool found) {
  if (score.counted) {
    ++counted;
    successes += score.success;
  } else {
    ++uncounted;
    false_alarms += found;
  }
}

}  // namespace trailswarm
