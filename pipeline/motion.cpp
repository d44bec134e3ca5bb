#include "pipeline/motion.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace trailswarm {
namespace {

cv::Matx33d scaling(double sx, double sy) {
  // Maps pixel centres: x' + 0.5 = sx (x + 0.5).
  return {sx, 0, 0.5 * sx - 0.5, 0, sy, 0.5 * sy - 0.5, 0, 0, 1};
}

// A homography between consecutive frames of a moving camera is close to the identity: reject
// results that flip, collapse or wildly rescale the image.
bool plausible(const cv::Matx33d& h, cv::Size size) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(h.val[i])) return false;
  const double det = h(0, 0) * h(1, 1) - h(0, 1) * h(1, 0);
  if (det < 0.5 || det > 2.0) return false;
  const double perspective = std::fabs(h(2, 0)) * size.width + std::fabs(h(2, 1)) * size.height;
  return perspective < 0.2;
}

}  // namespace

MotionEstimator::MotionEstimator(const Config& config) : params_(config.motion) {
  const cv::Size processing(config.frame.processing_width, config.frame.processing_height);
  grey_size_ =
      cv::Size(std::max(16, static_cast<int>(std::lround(processing.width * params_.scale))),
               std::max(16, static_cast<int>(std::lround(processing.height * params_.scale))));
  to_processing_ = {static_cast<double>(processing.width) / grey_size_.width,
                    static_cast<double>(processing.height) / grey_size_.height};
}

void MotionEstimator::reset() {
  has_previous_ = false;
}

MotionEstimate MotionEstimator::estimate(const cv::Mat& bgr) {
  MotionEstimate result;
  if (!params_.enabled) return result;
  cv::resize(bgr, small_, grey_size_, 0, 0, cv::INTER_AREA);
  cv::cvtColor(small_, grey_, cv::COLOR_BGR2GRAY);
  if (!has_previous_) {
    cv::swap(grey_, previous_grey_);
    has_previous_ = true;
    return result;
  }
  result.ok = false;
  cv::goodFeaturesToTrack(previous_grey_, corners_, params_.max_corners, params_.corner_quality,
                          params_.corner_min_distance);
  if (static_cast<int>(corners_.size()) >= params_.min_inliers) {
    cv::calcOpticalFlowPyrLK(previous_grey_, grey_, corners_, tracked_, status_, error_);
    from_.clear();
    to_.clear();
    for (std::size_t i = 0; i < corners_.size(); ++i) {
      if (!status_[i]) continue;
      from_.push_back(corners_[i]);
      to_.push_back(tracked_[i]);
    }
    if (static_cast<int>(from_.size()) >= params_.min_inliers) {
      const double threshold = params_.ransac_threshold / to_processing_.x;
      const cv::Mat h = cv::findHomography(from_, to_, cv::RANSAC, threshold, status_);
      int inliers = 0;
      for (std::uint8_t s : status_) inliers += s != 0;
      if (!h.empty() && inliers >= params_.min_inliers) {
        const cv::Point2d k = to_processing_;
        const cv::Matx33d up = scaling(k.x, k.y), down = scaling(1 / k.x, 1 / k.y);
        const cv::Matx33d candidate = up * cv::Matx33d(h) * down;
        if (plausible(candidate, bgr.size())) {
          result.homography = candidate;
          result.ok = true;
          result.inliers = inliers;
        }
      }
    }
  }
  cv::swap(grey_, previous_grey_);
  return result;
}

cv::Matx33d to_map_coordinates(const cv::Matx33d& h, cv::Size processing, cv::Size map) {
  const cv::Matx33d s = scaling(static_cast<double>(map.width) / processing.width,
                                static_cast<double>(map.height) / processing.height);
  return s * h * s.inv();
}

}  // namespace trailswarm
