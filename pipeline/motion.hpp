// Stage C: the projective transformation between consecutive frames (spec section 5), from
// Shi-Tomasi corners tracked by pyramidal Lucas-Kanade and a RANSAC homography.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/config.hpp"

namespace trailswarm {

struct MotionEstimate {
  cv::Matx33d homography = cv::Matx33d::eye();  // previous -> current, processing pixels
  bool ok = true;  // false: estimation failed and the identity is reported
  int inliers = 0;
};

class MotionEstimator {
 public:
  explicit MotionEstimator(const Config& config);

  void reset();
  // bgr: CV_8UC3 at processing size. The first frame after reset() returns the identity, ok.
  MotionEstimate estimate(const cv::Mat& bgr);

 private:
  MotionConfig params_;
  cv::Size grey_size_;
  cv::Point2d to_processing_;  // grey pixels -> processing pixels, per axis
  cv::Mat small_, grey_, previous_grey_;
  bool has_previous_ = false;
  std::vector<cv::Point2f> corners_, tracked_;
  std::vector<std::uint8_t> status_;
  std::vector<float> error_;
  std::vector<cv::Point2f> from_, to_;
};

// H expressed in map coordinates (pixel centres aligned): S H S^-1 with S the scaling from
// processing to map pixels.
cv::Matx33d to_map_coordinates(const cv::Matx33d& h, cv::Size processing, cv::Size map);

}  // namespace trailswarm
