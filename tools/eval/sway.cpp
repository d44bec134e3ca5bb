#include "tools/eval/sway.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace trailswarm::eval {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxPitch = 0.04;                           // of the output height
constexpr double kMaxRoll = 3.0 * std::numbers::pi / 180.0;  // radians
constexpr double kYawMargin = 1.05;  // pitch and roll can shave a little off the yaw shift

cv::Matx33d rotation(double yaw, double pitch, double roll) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cr = std::cos(roll), sr = std::sin(roll);
  const cv::Matx33d ry(cy, 0, sy, 0, 1, 0, -sy, 0, cy);
  const cv::Matx33d rx(1, 0, 0, 0, cp, -sp, 0, sp, cp);
  const cv::Matx33d rz(cr, -sr, 0, sr, cr, 0, 0, 0, 1);
  return rz * rx * ry;
}

// A smooth random curve over n frames starting at 0: one slow sinusoid (1 to 1.6 cycles, random
// direction) plus two weaker faster ones, so that it always swings to both sides.
std::vector<double> smooth_curve(int n, cv::RNG& rng) {
  const double c1 = rng.uniform(1.0, 1.6), c2 = rng.uniform(2.0, 3.0), c3 = rng.uniform(3.5, 5.0);
  const double p2 = rng.uniform(0.0, kTwoPi), p3 = rng.uniform(0.0, kTwoPi);
  const double sign = rng.uniform(0, 2) ? 1.0 : -1.0;
  std::vector<double> v(n);
  for (int t = 0; t < n; ++t) {
    const double u = static_cast<double>(t) / std::max(1, n - 1);
    v[t] = sign * std::sin(kTwoPi * c1 * u) +
           0.25 * (std::sin(kTwoPi * c2 * u + p2) - std::sin(p2)) +
           0.1 * (std::sin(kTwoPi * c3 * u + p3) - std::sin(p3));
  }
  return v;
}

// Scales the positive part of v to reach exactly +1 and the negative part exactly -1.
void normalise_both_sides(std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double neg = -*lo, pos = *hi;
  for (double& x : v) x = x > 0 ? x / pos : (x < 0 ? x / neg : 0.0);
}

// Scales v so that max |v| = 1.
void normalise_peak(std::vector<double>& v) {
  double peak = 0;
  for (double x : v) peak = std::max(peak, std::abs(x));
  if (peak > 0)
    for (double& x : v) x /= peak;
}

bool inside(const cv::Matx33d& h_inv, cv::Size out, cv::Size source) {
  for (const cv::Point2d p : {cv::Point2d(0, 0),
                              {out.width - 1.0, 0},
                              {0, out.height - 1.0},
                              {out.width - 1.0, out.height - 1.0}}) {
    const cv::Vec3d q = h_inv * cv::Vec3d(p.x, p.y, 1);
    if (q[2] <= 0) return false;
    const double x = q[0] / q[2], y = q[1] / q[2];
    // one pixel of margin for the bilinear neighbour
    if (x < 0 || y < 0 || x > source.width - 2.0 || y > source.height - 2.0) return false;
  }
  return true;
}

}  // namespace

SwayCamera sway_camera(cv::Size source, const SwayOptions& options, std::uint64_t key) {
  if (source.width < 16 || source.height < 16 || options.size.width < 16 ||
      options.size.height < 16 || options.frames < 10)
    throw std::invalid_argument(
        "sway: source and output must be at least 16x16 pixels, and a sequence 10 frames long");
  cv::RNG rng(options.seed * 0x9E3779B97F4A7C15ull ^ (key + 1) * 0xBF58476D1CE4E5B9ull);
  std::vector<double> yaw = smooth_curve(options.frames, rng);
  std::vector<double> pitch = smooth_curve(options.frames, rng);
  std::vector<double> roll = smooth_curve(options.frames, rng);
  normalise_both_sides(yaw);
  normalise_peak(pitch);
  normalise_peak(roll);

  const double f = source.width;
  SwayCamera camera;
  camera.k_source =
      cv::Matx33d(f, 0, 0.5 * (source.width - 1), 0, f, 0.5 * (source.height - 1), 0, 0, 1);
  const cv::Size out = options.size;
  // Largest scale (source pixels per output pixel) that keeps every view inside the still.
  for (double s = std::min(static_cast<double>(source.width) / out.width,
                           static_cast<double>(source.height) / out.height);
       s > 1e-3; s *= 0.99) {
    const double f_out = f / s;
    camera.k_output =
        cv::Matx33d(f_out, 0, 0.5 * (out.width - 1), 0, f_out, 0.5 * (out.height - 1), 0, 0, 1);
    const double max_yaw = std::atan(kYawMargin * options.max_shift * out.width / f_out);
    const double max_pitch = std::atan(kMaxPitch * out.height / f_out);
    camera.rotations.clear();
    bool fits = true;
    for (int t = 0; t < options.frames && fits; ++t) {
      camera.rotations.push_back(
          rotation(max_yaw * yaw[t], max_pitch * pitch[t], kMaxRoll * roll[t]));
      fits = inside(camera.homography(t).inv(), out, source);
    }
    if (fits) return camera;
  }
  throw std::invalid_argument("sway: no view of the requested sway fits inside the still");
}

void sway_frame(const SwayCamera& camera, int t, const cv::Mat& image, const cv::Mat& trail,
                cv::Size size, cv::Mat& frame_out, cv::Mat& trail_out) {
  const cv::Mat h(camera.homography(t));
  cv::warpPerspective(image, frame_out, h, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  if (trail.empty())
    trail_out.release();
  else
    cv::warpPerspective(trail, trail_out, h, size, cv::INTER_NEAREST, cv::BORDER_REPLICATE);
}

}  // namespace trailswarm::eval
