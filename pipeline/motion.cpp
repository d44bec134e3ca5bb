#include "pipeline/motion.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

#include <Eigen/Dense>

#include "core/rng.hpp"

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
// RANSAC: the probability of drawing one all-inlier sample, the iteration cap, and the seed of
// its Philox stream (its own, so it never repeats the swarm's draws).
constexpr double kConfidence = 0.995;
constexpr int kMaxRansacIterations = 2000;
constexpr std::uint64_t kRansacSeed = 0x6d6f74696f6eull;  // "motion"
// Sample triangles with a smaller area (normalised coordinates) are collinear.
constexpr double kCollinear = 1e-4;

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
  float w00, w10, w01, w11;
  explicit Bilinear(cv::Point2f p)
      : x(static_cast<int>(std::floor(p.x))), y(static_cast<int>(std::floor(p.y))) {
    const float fx = p.x - x, fy = p.y - y;
    w00 = (1 - fx) * (1 - fy);
    w10 = fx * (1 - fy);
    w01 = (1 - fx) * fy;
    w11 = fx * fy;
  }
  // The window row j (offsets -r..r) of `plane` around the point, into out[0, 2r + 1).
  void sample_row(const PaddedPlane& plane, int j, float* out) const {
    constexpr int r = MotionEstimator::kWindowRadius;
    const float* a = plane.row(y + j) + x - r;
    const float* b = plane.row(y + j + 1) + x - r;
    for (int i = 0; i < MotionEstimator::kWindowSide; ++i)
      out[i] = (w00 * a[i] + w10 * a[i + 1]) + (w01 * b[i] + w11 * b[i + 1]);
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

// Hartley normalisation: centroid to the origin, mean distance from it sqrt(2).
struct HartleyNormalisation {
  cv::Point2d centre;
  double scale = 1;
  cv::Matx33d forward() const {
    return {scale, 0, -scale * centre.x, 0, scale, -scale * centre.y, 0, 0, 1};
  }
  cv::Matx33d inverse() const { return {1 / scale, 0, centre.x, 0, 1 / scale, centre.y, 0, 0, 1}; }
};

HartleyNormalisation normalise(std::span<const cv::Point2f> points, std::vector<cv::Point2d>& out) {
  HartleyNormalisation n;
  for (cv::Point2f p : points) n.centre += cv::Point2d(p);
  n.centre *= 1.0 / points.size();
  double distance = 0;
  for (cv::Point2f p : points) distance += cv::norm(cv::Point2d(p) - n.centre);
  distance /= points.size();
  if (distance > 1e-9) n.scale = std::sqrt(2.0) / distance;
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = (cv::Point2d(points[i]) - n.centre) * n.scale;
  return n;
}

double cross(cv::Point2d a, cv::Point2d b, cv::Point2d c) {
  return (b - a).cross(c - a);
}

// The homography through four pairs, h33 = 1 (the points are normalised, so h33 is far from 0
// for any plausible motion). False for a degenerate sample: three points collinear, or a triangle
// whose orientation flips (no camera motion mirrors the image).
bool minimal_homography(const cv::Point2d* from, const cv::Point2d* to,
                        const std::array<int, 4>& sample, cv::Matx33d& h) {
  constexpr int kTriangles[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& t : kTriangles) {
    const double a = cross(from[sample[t[0]]], from[sample[t[1]]], from[sample[t[2]]]);
    const double b = cross(to[sample[t[0]]], to[sample[t[1]]], to[sample[t[2]]]);
    if (std::fabs(a) < kCollinear || std::fabs(b) < kCollinear || (a > 0) != (b > 0)) return false;
  }
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d p = from[sample[k]], q = to[sample[k]];
    a.row(2 * k) << p.x, p.y, 1, 0, 0, 0, -q.x * p.x, -q.x * p.y;
    a.row(2 * k + 1) << 0, 0, 0, p.x, p.y, 1, -q.y * p.x, -q.y * p.y;
    b(2 * k) = q.x;
    b(2 * k + 1) = q.y;
  }
  const Eigen::Matrix<double, 8, 1> x = a.partialPivLu().solve(b);
  if (!x.allFinite()) return false;
  h = {x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), 1};
  return true;
}

// RANSAC iterations for `confidence` of one all-inlier sample at this inlier ratio.
int iterations_needed(int inliers, int count) {
  const double all_inliers = std::pow(static_cast<double>(inliers) / count, 4);
  if (all_inliers >= 1) return 1;
  const double needed = std::log(1 - kConfidence) / std::log(1 - all_inliers);
  return needed < kMaxRansacIterations ? static_cast<int>(std::ceil(needed)) : kMaxRansacIterations;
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
  for (Pyramid& pyramid : pyramids_) pyramid = make_pyramid(grey_size_);
  pyramid_row_.resize(grey_size_.width);
  corner_score_.resize(grey_size_.area());
  candidates_.resize(grey_size_.area());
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
  const int channels = 3 * processing_size_.width;
  const kernels::ResampleAxis &rows = to_grey_.y, &columns = to_grey_.x;
  for (int y = 0; y < grey.height(); ++y) {
    // The area sum of the BGR rows under grey row y first (contiguous, vectorises) ...
    std::fill(sum, sum + channels, 0.0f);
    for (int k = 0; k < rows.taps; ++k) {
      const std::size_t tap = static_cast<std::size_t>(k) * rows.out_size + y;
      const float weight = rows.weight[tap];
      if (weight == 0) continue;  // an unused tap
      const std::uint8_t* source = bgr.ptr<std::uint8_t>(rows.index[tap]);
      for (int i = 0; i < channels; ++i) sum[i] += weight * source[i];
    }
    // ... then along the row, converting to grey with cv::COLOR_BGR2GRAY's weights.
    float* out = grey.row(y);
    for (int x = 0; x < grey.width(); ++x) {
      float acc = 0;
      for (int k = 0; k < columns.taps; ++k) {
        const std::size_t tap = static_cast<std::size_t>(k) * columns.out_size + x;
        const float* p = sum + 3 * columns.index[tap];
        acc += columns.weight[tap] * (0.114f * p[0] + 0.587f * p[1] + 0.299f * p[2]);
      }
      out[x] = acc;
    }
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
    float* score = corner_score_.data() + y * w;
    for (int x = kCornerMargin; x < w - kCornerMargin; ++x) {
      float xx = 0, xy = 0, yy = 0;
      for (int j = -1; j <= 1; ++j) {
        const float *dx = level.dx.row(y + j) + x, *dy = level.dy.row(y + j) + x;
        for (int i = -1; i <= 1; ++i) {
          xx += dx[i] * dx[i];
          xy += dx[i] * dy[i];
          yy += dy[i] * dy[i];
        }
      }
      score[x] = min_eigenvalue(xx, xy, yy);
      best = std::max(best, score[x]);
    }
  }
  // Candidates: 3x3 local maxima above the quality level, relative to the best corner.
  const float threshold = params_.corner_quality * best;
  int n = 0;
  for (int y = kCornerMargin; y < h - kCornerMargin; ++y)
    for (int x = kCornerMargin; x < w - kCornerMargin; ++x) {
      const float* s = corner_score_.data() + y * w + x;
      if (!(*s > threshold)) continue;
      // The margin's scores stay 0 (from construction): they never beat a candidate.
      bool maximum = true;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) maximum = maximum && !(s[j * w + i] > *s);
      if (maximum) candidates_[n++] = {*s, y * w + x};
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
    float xx = 0, xy = 0, yy = 0;
    for (int j = -r; j <= r; ++j) {
      float* t = window_.data() + (j + r) * side;
      float* tx = window_dx_.data() + (j + r) * side;
      float* ty = window_dy_.data() + (j + r) * side;
      at_p.sample_row(template_level.image, j, t);
      at_p.sample_row(template_level.dx, j, tx);
      at_p.sample_row(template_level.dy, j, ty);
      for (int i = 0; i < side; ++i) {
        xx += tx[i] * tx[i];
        xy += tx[i] * ty[i];
        yy += ty[i] * ty[i];
      }
    }
    const float det = xx * yy - xy * xy;
    // Too little structure to fix both directions: coarse levels keep the guess, the finest
    // loses the point.
    if (min_eigenvalue(xx, xy, yy) < kMinStructure * side * side || !(det > 0)) {
      if (l == 0) return false;
      continue;
    }
    bool converged = false;
    cv::Point2f previous_step(0, 0);
    std::array<float, side> row;
    for (int iteration = 0; iteration < kMaxIterations && !converged; ++iteration) {
      const cv::Point2f q = p + d;
      if (!inside(q, target)) {
        if (l == 0) return false;
        break;
      }
      const Bilinear at_q(q);
      float bx = 0, by = 0;
      for (int j = -r; j <= r; ++j) {
        at_q.sample_row(target, j, row.data());
        const int k = (j + r) * side;
        for (int i = 0; i < side; ++i) {
          const float e = window_[k + i] - row[i];
          bx += e * window_dx_[k + i];
          by += e * window_dy_[k + i];
        }
      }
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

int MotionEstimator::fit_homography(const std::vector<cv::Point2f>& from,
                                    const std::vector<cv::Point2f>& to, int pairs, double threshold,
                                    std::uint32_t sample_stream, cv::Matx33d& homography,
                                    std::vector<std::uint8_t>& inlier) {
  const std::size_t size = pairs;
  CV_Assert(size <= from.size() && size <= to.size() && size <= inlier.size() &&
            size <= normalised_from_.size());
  const int n = pairs;
  if (n < 4) return 0;
  // Everything below runs on normalised points (well conditioned); the threshold follows the
  // target points' scale.
  const HartleyNormalisation from_n = normalise(std::span(from).first(size), normalised_from_);
  const HartleyNormalisation to_n = normalise(std::span(to).first(size), normalised_to_);
  const double t = threshold * to_n.scale;

  RngStream rng(kRansacSeed, sample_stream, Feature::kIntensity, 0);
  cv::Matx33d best;
  int best_count = 0, iterations = kMaxRansacIterations;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    std::array<int, 4> sample;
    for (int k = 0; k < 4; ++k) do
        sample[k] = rng.below(n);
      while (std::find(sample.begin(), sample.begin() + k, sample[k]) != sample.begin() + k);
    cv::Matx33d h;
    if (!minimal_homography(normalised_from_.data(), normalised_to_.data(), sample, h)) continue;
    const int count = classify(h, n, t, inlier_);
    if (count > best_count) {
      best_count = count;
      best = h;
      iterations = std::min(iterations, iterations_needed(count, n));
    }
  }
  if (best_count < 4) return 0;
  // Least-squares refits on the inliers, kept while they do not lose inliers.
  best_count = classify(best, n, t, best_inlier_);
  for (int round = 0; round < 2; ++round) {
    const cv::Matx33d h = refit(n, best_inlier_);
    const int count = classify(h, n, t, inlier_);
    if (count < best_count) break;
    best = h;
    best_count = count;
    std::swap(inlier_, best_inlier_);
  }
  const cv::Matx33d h = to_n.inverse() * best * from_n.forward();
  if (!(std::fabs(h(2, 2)) > 1e-12)) return 0;
  homography = h * (1 / h(2, 2));
  std::copy_n(best_inlier_.begin(), n, inlier.begin());
  return best_count;
}

int MotionEstimator::classify(const cv::Matx33d& h, int count, double threshold,
                              std::vector<std::uint8_t>& inlier) const {
  int inliers = 0;
  for (int i = 0; i < count; ++i) {
    const cv::Point2d p = normalised_from_[i], q = normalised_to_[i];
    const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
    const double u = (h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w - q.x;
    const double v = (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w - q.y;
    inlier[i] = u * u + v * v <= threshold * threshold;  // false for w = 0 (NaN)
    inliers += inlier[i];
  }
  return inliers;
}

// Direct linear transform: the unit vector h minimising |A h| over the pairs' equations, the
// eigenvector of A^T A with the smallest eigenvalue.
cv::Matx33d MotionEstimator::refit(int count, const std::vector<std::uint8_t>& inlier) const {
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < count; ++i) {
    if (!inlier[i]) continue;
    const cv::Point2d p = normalised_from_[i], q = normalised_to_[i];
    Eigen::Matrix<double, 9, 1> a, b;
    a << p.x, p.y, 1, 0, 0, 0, -q.x * p.x, -q.x * p.y, -q.x;
    b << 0, 0, 0, p.x, p.y, 1, -q.y * p.x, -q.y * p.y, -q.y;
    normal.noalias() += a * a.transpose();
    normal.noalias() += b * b.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> solver(normal);
  const Eigen::Matrix<double, 9, 1> h = solver.eigenvectors().col(0);
  return {h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8)};
}

cv::Matx33d to_map_coordinates(const cv::Matx33d& h, cv::Size processing, cv::Size map) {
  const cv::Matx33d s = scaling(static_cast<double>(map.width) / processing.width,
                                static_cast<double>(map.height) / processing.height);
  return s * h * s.inv();
}

}  // namespace trailswarm
