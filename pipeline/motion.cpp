#include "pipeline/motion.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/map_kernels.hpp"

namespace trailswarm {
namespace {

// Lucas-Kanade: iterations per level, the step (pixels) below which they stop, and the smallest
// eigenvalue of the window's structure tensor per pixel ((grey levels / pixel)^2) below which the
// window is too flat to track (OpenCV's minEigThreshold 1e-4 in these units).
constexpr int kMaxIterations = 20;
constexpr float kConvergence = 0.01f;
constexpr float kMinStructure = 0.1f;
// Corners keep their Lucas-Kanade window inside the image, and so must tracked points: a window
// over the edge reads the replicated border, which does not move with the scene and pulls the
// track towards zero motion (on the YCOR sway frames a 2-pixel margin doubled the error).
constexpr int kCornerMargin = MotionEstimator::kWindowRadius + 1;
// A window at a point inside the image never reads past the padding.
static_assert(PaddedPlane::kBorder >= MotionEstimator::kWindowRadius + 2);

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

// Sobel derivatives divided by 8, i.e. grey levels per pixel.
void sobel(MotionEstimator::Level& level) {
  const PaddedPlane& image = level.image;
  for (int y = 0; y < image.height(); ++y) {
    const float *up = image.row(y - 1), *mid = image.row(y), *down = image.row(y + 1);
    float *dx = level.dx.row(y), *dy = level.dy.row(y);
    for (int x = 0; x < image.width(); ++x) {
      dx[x] = 0.125f * ((up[x + 1] - up[x - 1]) + 2.0f * (mid[x + 1] - mid[x - 1]) +
                        (down[x + 1] - down[x - 1]));
      dy[x] = 0.125f *
              ((down[x - 1] - up[x - 1]) + 2.0f * (down[x] - up[x]) + (down[x + 1] - up[x + 1]));
    }
  }
  level.dx.replicate_border();
  level.dy.replicate_border();
}

// Bilinear weights of a point's fractional part; every pixel of a window at integer offsets from
// the point shares them.
struct Bilinear {
  int x, y;
  float weights[4];  // of (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1)
  explicit Bilinear(cv::Point2f p)
      : x(static_cast<int>(std::floor(p.x))), y(static_cast<int>(std::floor(p.y))) {
    const float fx = p.x - x, fy = p.y - y;
    weights[0] = (1 - fx) * (1 - fy);
    weights[1] = fx * (1 - fy);
    weights[2] = (1 - fx) * fy;
    weights[3] = fx * fy;
  }
  // The window (offsets -r..r) of `plane` around the point (kernels::bilinear_window).
  void sample_window(const PaddedPlane& plane, float* out) const {
    constexpr int r = MotionEstimator::kWindowRadius;
    kernels::bilinear_window(plane.row(y - r) + x - r, plane.stride(), MotionEstimator::kWindowSide,
                             weights, out);
  }
};

bool inside(cv::Point2f p, const PaddedPlane& plane, float margin = 0) {
  return p.x >= margin && p.y >= margin && p.x <= plane.width() - 1 - margin &&
         p.y <= plane.height() - 1 - margin;
}

// Smaller eigenvalue of the symmetric 2x2 matrix [xx xy; xy yy].
template <typename T>
T min_eigenvalue(T xx, T xy, T yy) {
  const T half_difference = T(0.5) * (xx - yy);
  return T(0.5) * (xx + yy) - std::sqrt(half_difference * half_difference + xy * xy);
}

}  // namespace

PaddedPlane::PaddedPlane(int width, int height)
    : width_(width),
      height_(height),
      stride_(width + 2 * kBorder),
      pixels_(static_cast<std::size_t>(stride_) * (height + 2 * kBorder), 0.0f) {}

void PaddedPlane::replicate_border() {
  for (int y = 0; y < height_; ++y) {
    float* r = row(y);
    std::fill(r - kBorder, r, r[0]);
    std::fill(r + width_, r + width_ + kBorder, r[width_ - 1]);
  }
  for (int y = 1; y <= kBorder; ++y) {
    std::copy_n(row(0) - kBorder, stride_, row(-y) - kBorder);
    std::copy_n(row(height_ - 1) - kBorder, stride_, row(height_ - 1 + y) - kBorder);
  }
}

MotionEstimator::MotionEstimator(const Config& config) : params_(config.motion) {
  processing_size_ = {config.frame.processing_width, config.frame.processing_height};
  grey_size_ = cv::Size(
      std::max(16, static_cast<int>(std::lround(processing_size_.width * params_.scale))),
      std::max(16, static_cast<int>(std::lround(processing_size_.height * params_.scale))));
  to_processing_ = {static_cast<double>(processing_size_.width) / grey_size_.width,
                    static_cast<double>(processing_size_.height) / grey_size_.height};
  to_grey_ = kernels::make_resampling(processing_size_.width, processing_size_.height,
                                      grey_size_.width, grey_size_.height, 1);
  row_sum_.resize(3 * processing_size_.width);
  grey_row_.resize(processing_size_.width);
  for (Pyramid& pyramid : pyramids_) pyramid = make_pyramid(grey_size_);
  pyramid_row_.resize(grey_size_.width);
  corner_score_.resize(grey_size_.area());
  candidates_.resize(grey_size_.area());
  maxima_.resize(grey_size_.width + kernels::kMaximaSlack);
  const std::size_t n = params_.max_corners;
  for (auto* points : {&corners_, &tracked_, &from_, &to_}) points->resize(n);
  for (auto* points : {&normalised_from_, &normalised_to_}) points->resize(n);
  for (auto* mask : {&found_, &inlier_, &best_inlier_}) mask->resize(n);
}

MotionEstimator::Pyramid MotionEstimator::make_pyramid(cv::Size size) {
  Pyramid pyramid;
  for (Level& level : pyramid) {
    level = {PaddedPlane(size.width, size.height), PaddedPlane(size.width, size.height),
             PaddedPlane(size.width, size.height)};
    size = {(size.width + 1) / 2, (size.height + 1) / 2};
  }
  return pyramid;
}

void MotionEstimator::reset() {
  has_previous_ = false;
  frames_since_reset_ = 0;
}

MotionEstimate MotionEstimator::estimate(const cv::Mat& bgr) {
  if (!params_.enabled) return {};
  const int current = 1 - previous_;
  build_pyramid(bgr, pyramids_[current]);
  const MotionEstimate result =
      has_previous_ ? measure(pyramids_[previous_], pyramids_[current]) : MotionEstimate{};
  previous_ = current;
  has_previous_ = true;
  ++frames_since_reset_;
  return result;
}

MotionEstimate MotionEstimator::measure(const Pyramid& previous, const Pyramid& current) {
  const MotionEstimate failure{cv::Matx33d::eye(), false, 0};
  const int corners = detect_corners(previous, corners_);
  if (corners < params_.min_inliers) return failure;
  track(previous, current, corners_, corners, tracked_, found_);
  int tracked = 0;
  for (int i = 0; i < corners; ++i)
    if (found_[i]) {
      from_[tracked] = corners_[i];
      to_[tracked] = tracked_[i];
      ++tracked;
    }
  if (tracked < params_.min_inliers) return failure;
  cv::Matx33d h;
  const int inliers =
      fit_homography(from_, to_, tracked, params_.ransac_threshold / to_processing_.x,
                     frames_since_reset_, h, inlier_);
  if (inliers < params_.min_inliers) return failure;
  const cv::Point2d k = to_processing_;
  const cv::Matx33d candidate = scaling(k.x, k.y) * h * scaling(1 / k.x, 1 / k.y);
  if (!plausible(candidate, processing_size_)) return failure;
  return {candidate, true, inliers};
}

void MotionEstimator::build_pyramid(const cv::Mat& bgr, Pyramid& pyramid) {
  CV_Assert(bgr.type() == CV_8UC3 && bgr.size() == processing_size_ &&
            pyramid[0].image.width() == grey_size_.width &&
            pyramid[0].image.height() == grey_size_.height);
  PaddedPlane& grey = pyramid[0].image;
  float* sum = row_sum_.data();
  const PlaneView<const std::uint8_t> source = byte_view(bgr);
  for (int y = 0; y < grey.height(); ++y) {
    // The area sum of the BGR rows under grey row y first (contiguous) ...
    kernels::resample_rows(source, to_grey_.y, y, sum);
    // ... then converted to grey with cv::COLOR_BGR2GRAY's weights and resampled along the row.
    kernels::resample_grey_row(sum, to_grey_.x, grey_row_.data(), grey.row(y));
  }
  grey.replicate_border();
  sobel(pyramid[0]);
  for (int l = 1; l < kLevels; ++l) {
    kernels::pyr_down(std::as_const(pyramid[l - 1].image).interior(), pyramid_row_.data(),
                      pyramid[l].image.interior());
    pyramid[l].image.replicate_border();
    sobel(pyramid[l]);
  }
}

int MotionEstimator::detect_corners(const Pyramid& pyramid, std::vector<cv::Point2f>& corners) {
  const Level& level = pyramid[0];
  const int w = level.image.width(), h = level.image.height();
  // Shi-Tomasi: the smaller eigenvalue of the structure tensor summed over a 3x3 block.
  float best = 0;
  for (int y = kCornerMargin; y < h - kCornerMargin; ++y) {
    const float* dx[3] = {level.dx.row(y - 1) + kCornerMargin, level.dx.row(y) + kCornerMargin,
                          level.dx.row(y + 1) + kCornerMargin};
    const float* dy[3] = {level.dy.row(y - 1) + kCornerMargin, level.dy.row(y) + kCornerMargin,
                          level.dy.row(y + 1) + kCornerMargin};
    best =
        std::max(best, kernels::min_eigenvalue_row(dx, dy, w - 2 * kCornerMargin,
                                                   corner_score_.data() + y * w + kCornerMargin));
  }
  // Candidates: 3x3 local maxima above the quality level, relative to the best corner.
  const float threshold = params_.corner_quality * best;
  // (The margin's scores stay 0 from construction: they never beat a candidate.)
  int n = 0;
  const int inner = w - 2 * kCornerMargin;
  for (int y = kCornerMargin; y < h - kCornerMargin; ++y) {
    const float* row = corner_score_.data() + y * w + kCornerMargin;
    const int maxima =
        kernels::local_maxima_row(row - w, row, row + w, inner, threshold, false, maxima_.data());
    for (int k = 0; k < maxima; ++k)
      candidates_[n++] = {row[maxima_[k]], y * w + kCornerMargin + maxima_[k]};
  }
  // Strongest first; equal scores in raster order, so the selection is deterministic.
  std::sort(candidates_.begin(), candidates_.begin() + n,
            [](const Candidate& a, const Candidate& b) {
              return a.score > b.score || (a.score == b.score && a.index < b.index);
            });
  // Greedy minimum distance: a candidate too close to a stronger accepted corner is dropped.
  const float min_distance2 = params_.corner_min_distance * params_.corner_min_distance;
  const int capacity = std::min<int>(params_.max_corners, static_cast<int>(corners.size()));
  int count = 0;
  for (int c = 0; c < n && count < capacity; ++c) {
    const cv::Point2f p(static_cast<float>(candidates_[c].index % w),
                        static_cast<float>(candidates_[c].index / w));
    bool far = true;
    for (int k = 0; k < count && far; ++k) {
      const cv::Point2f d = p - corners[k];
      far = d.dot(d) >= min_distance2;
    }
    if (far) corners[count++] = p;
  }
  return count;
}

void MotionEstimator::track(const Pyramid& from, const Pyramid& to,
                            const std::vector<cv::Point2f>& corners, int count,
                            std::vector<cv::Point2f>& tracked, std::vector<std::uint8_t>& found) {
  for (int i = 0; i < count; ++i) found[i] = track_point(from, to, corners[i], tracked[i]);
}

// Pyramidal Lucas-Kanade (Bouguet): at each level, from the coarsest, Gauss-Newton steps on the
// displacement d minimise the window's sum of (J(p + d + w) - I(p + w))^2, with the previous
// frame's gradients standing in for the current frame's; the result seeds the next finer level.
bool MotionEstimator::track_point(const Pyramid& from, const Pyramid& to, cv::Point2f corner,
                                  cv::Point2f& tracked) {
  constexpr int r = kWindowRadius, side = kWindowSide;
  cv::Point2f d(0, 0);
  for (int l = kLevels - 1; l >= 0; --l) {
    if (l < kLevels - 1) d *= 2.0f;
    const cv::Point2f p = corner * (1.0f / static_cast<float>(1 << l));
    const Level& template_level = from[l];
    const PaddedPlane& target = to[l].image;
    // The template window and its gradients: fixed for the level.
    const Bilinear at_p(p);
    at_p.sample_window(template_level.image, window_.data());
    at_p.sample_window(template_level.dx, window_dx_.data());
    at_p.sample_window(template_level.dy, window_dy_.data());
    const float xx = kernels::partial_dot(window_dx_.data(), window_dx_.data(), kWindowFloats);
    const float xy = kernels::partial_dot(window_dx_.data(), window_dy_.data(), kWindowFloats);
    const float yy = kernels::partial_dot(window_dy_.data(), window_dy_.data(), kWindowFloats);
    const float det = xx * yy - xy * xy;
    // Too little structure to fix both directions: coarse levels keep the guess, the finest
    // loses the point.
    if (min_eigenvalue(xx, xy, yy) < kMinStructure * side * side || !(det > 0)) {
      if (l == 0) return false;
      continue;
    }
    bool converged = false;
    cv::Point2f previous_step(0, 0);
    for (int iteration = 0; iteration < kMaxIterations && !converged; ++iteration) {
      const cv::Point2f q = p + d;
      if (!inside(q, target)) {
        if (l == 0) return false;
        break;
      }
      const Bilinear at_q(q);
      at_q.sample_window(target, target_.data());
      float bx, by;
      kernels::partial_mismatch_dots(window_.data(), target_.data(), window_dx_.data(),
                                     window_dy_.data(), kWindowFloats, bx, by);
      const cv::Point2f step((yy * bx - xy * by) / det, (xx * by - xy * bx) / det);
      d += step;
      converged = step.dot(step) < kConvergence * kConvergence;
      // Oscillating between two positions: settle in the middle.
      const cv::Point2f swing = step + previous_step;
      if (!converged && iteration > 0 && swing.dot(swing) < kConvergence * kConvergence) {
        d -= 0.5f * step;
        converged = true;
      }
      previous_step = step;
    }
    if (l == 0) {
      if (!converged) return false;
      tracked = corner + d;
      return inside(tracked, target, r);
    }
  }
  return false;  // not reached: level 0 returns
}

cv::Matx33d to_map_coordinates(const cv::Matx33d& h, cv::Size processing, cv::Size map) {
  const cv::Matx33d s = scaling(static_cast<double>(map.width) / processing.width,
                                static_cast<double>(map.height) / processing.height);
  return s * h * s.inv();
}

}  // namespace trailswarm
