// The success measure of spec section 9 (paper section 5): a frame is a success when the trail
// blob lies entirely inside the ground-truth trail region.
#pragma once

#include <opencv2/core.hpp>
#include <trailswarm/types.hpp>

namespace trailswarm {

struct FrameScore {
  bool counted = false;        // the ground truth holds at least min_trail_fraction trail
  bool success = false;        // counted, a blob exists, and all of it is trail
  double inside_fraction = 0;  // share of blob pixels on the trail (0 without a blob)
};

// blob: CV_8U mask at ground-truth size (the result's mask_input); trail: CV_8U, non-zero = trail.
FrameScore score_frame(const cv::Mat& blob, bool found, const cv::Mat& trail,
                       double min_trail_fraction = 0.01);

struct SuccessTally {
  int counted = 0, successes = 0;
  int uncounted = 0, false_alarms = 0;  // frames with (almost) no trail; of those, with a blob
  void add(const FrameScore& score, bool found);
  double rate_percent() const { return counted ? 100.0 * successes / counted : 0.0; }
};

}  // namespace trailswarm
