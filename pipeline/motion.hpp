// Stage C: the projective transformation between consecutive frames (spec section 5), from
// Shi-Tomasi corners tracked by pyramidal Lucas-Kanade (motion.cpp) and a RANSAC homography
// (homography_fit.cpp).
//
// Every buffer is sized at construction, so estimate() does not allocate; it runs on one thread
// (stage C already runs beside stages A and B) and RANSAC draws from a Philox stream keyed by the
// frame count since reset(), so results are deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>

#include "core/aligned.hpp"
#include "core/map.hpp"
#include "kernels/map_kernels.hpp"
#include "kernels/resample_kernels.hpp"

namespace trailswarm {

struct MotionEstimate {
  cv::Matx33d homography = cv::Matx33d::eye();  // previous -> current, processing pixels
  bool ok = true;  // false: estimation failed and the identity is reported
  int inliers = 0;
};

// A planar float image with a replicated border wide enough for every window the estimator
// reads, so that pyramid, gradient and Lucas-Kanade loops never test for the image edge.
class PaddedPlane {
 public:
  static constexpr int kBorder = 9;  // the Lucas-Kanade window radius plus 2

  PaddedPlane() = default;
  PaddedPlane(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  int stride() const { return stride_; }
  // Row y in [-kBorder, height + kBorder); pixel x in [-kBorder, width + kBorder).
  float* row(int y) { return pixels_.data() + (y + kBorder) * stride_ + kBorder; }
  const float* row(int y) const { return pixels_.data() + (y + kBorder) * stride_ + kBorder; }
  float at(int x, int y) const { return row(y)[x]; }
  MapView interior() const { return {row(0), width_, height_, stride_}; }
  MapSpan interior() { return {row(0), width_, height_, stride_}; }
  void replicate_border();

 private:
  int width_ = 0, height_ = 0, stride_ = 0;
  std::vector<float> pixels_;
};

class MotionEstimator {
 public:
  static constexpr int kLevels = 3;        // Lucas-Kanade pyramid levels
  static constexpr int kWindowRadius = 7;  // 15x15 Lucas-Kanade window
  static constexpr int kWindowSide = 2 * kWindowRadius + 1;

  explicit MotionEstimator(const Config& config);

  void reset();
  // bgr: CV_8UC3 at processing size. The first frame after reset() returns the identity, ok.
  MotionEstimate estimate(const cv::Mat& bgr);

  // The stages of estimate(), public for the tests. Grey-frame pixels throughout.
  struct Level {
    PaddedPlane image, dx, dy;  // grey levels and their Sobel derivatives per pixel
  };
  using Pyramid = std::array<Level, kLevels>;
  // A pyramid for grey frames of `size` (allocates: construction and tests only).
  static Pyramid make_pyramid(cv::Size size);
  // Fills `pyramid` (from make_pyramid(grey_size())) from a processing-size BGR frame: grey,
  // area-downsampled to the grey size.
  void build_pyramid(const cv::Mat& bgr, Pyramid& pyramid);
  // Shi-Tomasi corners of level 0, best first; returns how many (at most motion.max_corners
  // and corners.size()). (No std::span in this header: it is installed for C++17 users too.)
  int detect_corners(const Pyramid& pyramid, std::vector<cv::Point2f>& corners);
  // Tracks corners[0, count) from `from` into `to`; tracked[i] is valid where found[i] is 1.
  void track(const Pyramid& from, const Pyramid& to, const std::vector<cv::Point2f>& corners,
             int count, std::vector<cv::Point2f>& tracked, std::vector<std::uint8_t>& found);
  // RANSAC homography from[i] -> to[i], i < pairs <= motion.max_corners, refitted on its
  // inliers, which it marks in `inlier`; `threshold` is the inlier distance in pixels and
  // `sample_stream` keys the sampler. Returns the inlier count, 0 when no model was found.
  int fit_homography(const std::vector<cv::Point2f>& from, const std::vector<cv::Point2f>& to,
                     int pairs, double threshold, std::uint32_t sample_stream,
                     cv::Matx33d& homography, std::vector<std::uint8_t>& inlier);
  cv::Size grey_size() const { return grey_size_; }

 private:
  struct Candidate {
    float score;
    int index;  // y * width + x
  };
  MotionEstimate measure(const Pyramid& previous, const Pyramid& current);
  // Lucas-Kanade for one corner, coarse to fine; false when it is lost.
  bool track_point(const Pyramid& from, const Pyramid& to, cv::Point2f corner,
                   cv::Point2f& tracked);
  // Marks the pairs that h maps within `threshold` (normalised coordinates); returns how many.
  int classify(const cv::Matx33d& h, int count, double threshold,
               std::vector<std::uint8_t>& inlier) const;
  // Least-squares (algebraic) homography of the marked pairs, normalised coordinates.
  cv::Matx33d refit(int count, const std::vector<std::uint8_t>& inlier) const;

  MotionConfig params_;
  cv::Size processing_size_, grey_size_;
  cv::Point2d to_processing_;          // grey pixels -> processing pixels, per axis
  kernels::Resampling to_grey_;        // area taps, processing -> grey size (channels = 1)
  AlignedVector<float> row_sum_;       // BGR, one processing row: the vertical area sum
  AlignedVector<float> grey_row_;      // the grey levels of row_sum_
  AlignedVector<float> pyramid_row_;   // pyr_down's scratch row
  AlignedVector<float> corner_score_;  // min eigenvalue per level-0 pixel
  std::vector<Candidate> candidates_;  // corner candidates, sorted
  std::vector<std::int32_t> maxima_;   // one row's candidates (kernels::local_maxima_row)
  std::array<Pyramid, 2> pyramids_;    // the previous frame's and the current one
  int previous_ = 0;                   // which pyramid holds the previous frame
  bool has_previous_ = false;
  std::uint32_t frames_since_reset_ = 0;
  std::vector<cv::Point2f> corners_, tracked_, from_, to_;
  std::vector<cv::Point2d> normalised_from_, normalised_to_;  // RANSAC works on these
  std::vector<std::uint8_t> found_, inlier_, best_inlier_;
  // The window's samples (kernels::bilinear_window): kWindowSide rows of kPartialSums floats.
  static_assert(kWindowSide <= kernels::kPartialSums);
  static constexpr int kWindowFloats = kWindowSide * kernels::kPartialSums;
  alignas(64) std::array<float, kWindowFloats> window_{}, window_dx_{}, window_dy_{}, target_{};
};

// H expressed in map coordinates (pixel centres aligned): S H S^-1 with S the scaling from
// processing to map pixels.
cv::Matx33d to_map_coordinates(const cv::Matx33d& h, cv::Size processing, cv::Size map);

}  // namespace trailswarm
