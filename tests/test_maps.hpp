// Synthetic maps shared by the tests.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/map.hpp"

namespace trailswarm::testing_maps {

// Uniform noise in [0,1), deterministic.
inline cv::Mat noise(int w, int h, std::uint32_t seed) {
  cv::Mat m(h, w, CV_32F);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
  return m;
}

// A bright vertical band (trail-like) with its centre at centre_fraction of the width, narrowing
// upwards, on a noisy dim background; values in [0,1].
inline cv::Mat trail_like(int w, int h, std::uint32_t seed, double centre_fraction) {
  cv::Mat m = noise(w, h, seed) * 0.3;
  for (int y = 0; y < h; ++y) {
    const double half = 0.05 * w + 0.25 * w * y / h;
    const double c = centre_fraction * w;
    for (int x = 0; x < w; ++x)
      if (std::abs(x - c) < half) m.at<float>(y, x) += 0.6f;
  }
  cv::min(m, 1.0, m);
  return m;
}

// A smooth, textured 8-bit BGR image: blurred colour noise under random coloured discs, blurred
// again so that gradients (corners, pyramid levels) are well defined. Deterministic.
inline cv::Mat textured_bgr(int w, int h, std::uint32_t seed, int discs = 250) {
  cv::Mat image(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(), 2.0);
  for (int i = 0; i < discs; ++i) {
    // One draw per statement, in the order GCC on x86-64 drew them as constructor arguments
    // (right to left; the order is unspecified, and arm64 takes them left to right).
    const int y = rng.uniform(0, h), x = rng.uniform(0, w);
    const int radius = rng.uniform(3, 1 + std::max(4, w / 25));
    const int red = rng.uniform(0, 256), green = rng.uniform(0, 256), blue = rng.uniform(0, 256);
    cv::circle(image, {x, y}, radius, cv::Scalar(blue, green, red), cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(image, image, cv::Size(), 1.5);
  return image;
}

inline int count_different_bits(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous());
  int different = 0;
  const std::size_t n = a.total() * a.elemSize();
  for (std::size_t i = 0; i < n; ++i) different += a.data[i] != b.data[i];
  return different;
}

// A trail that curves to the right as it recedes, widening towards the camera, in one colour on
// grass of another (a little texture, so that the grass is not flat): a 640x480 BGR frame and
// its trail mask (255 on the trail).
struct CurvingTrail {
  cv::Mat frame, trail;
};
inline CurvingTrail curving_trail() {
  CurvingTrail c{cv::Mat(480, 640, CV_8UC3), cv::Mat::zeros(480, 640, CV_8U)};
  cv::RNG rng(11);
  rng.fill(c.frame, cv::RNG::UNIFORM, cv::Scalar(30, 125, 50), cv::Scalar(50, 155, 70));
  for (int y = 0; y < 480; ++y) {
    const double far = (479.0 - y) / 479, centre = 320 + 300 * far * far, half = 100 - 80 * far;
    c.trail(cv::Range(y, y + 1), cv::Range(cvRound(centre - half), cvRound(centre + half))) = 255;
  }
  c.frame.setTo(cv::Scalar(120, 150, 190), c.trail);
  return c;
}

// A straight trail entering at the bottom edge of a frame: a trapezoid from its bottom edge
// (centre bottom_x, half-width bottom_half at y = the frame's height) to its top row top_y
// (centre top_x, half-width top_half), in frame pixels.
struct Trapezoid {
  double bottom_x, bottom_half, top_y, top_x, top_half;

  Trapezoid shifted(double dx) const {
    return {bottom_x + dx, bottom_half, top_y, top_x + dx, top_half};
  }
  bool contains(double x, double y, double height) const {
    if (y < top_y || y > height) return false;
    const double t = (height - y) / (height - top_y);  // 0 at the bottom edge, 1 at the top row
    const double centre = bottom_x + (top_x - bottom_x) * t;
    const double half = bottom_half + (top_half - bottom_half) * t;
    return std::abs(x - centre) < half;
  }
  // CV_8U at map size, 255 where a map pixel's centre, scale frame pixels per map pixel, is inside.
  cv::Mat map_mask(cv::Size map, double scale) const {
    cv::Mat mask(map, CV_8U);
    for (int y = 0; y < map.height; ++y)
      for (int x = 0; x < map.width; ++x)
        mask.at<std::uint8_t>(y, x) =
            contains((x + 0.5) * scale, (y + 0.5) * scale, map.height * scale) ? 255 : 0;
    return mask;
  }
};

// Coarse-textured grass (green, each pixel its own brightness), and on it, when trail is given,
// a smooth tan trail: a clear trail in colour and texture. shift_x moves the whole view (grass and
// trail) right by that many pixels, as a camera turning left would: the trail is then
// trail->shifted(shift_x), |shift_x| <= 64. Deterministic.
inline cv::Mat grass_scene(cv::Size size, std::uint32_t seed, const Trapezoid* trail = nullptr,
                           int shift_x = 0) {
  constexpr int kPad = 64;
  CV_Assert(std::abs(shift_x) <= kPad);
  cv::Mat canvas(size.height, size.width + 2 * kPad, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(canvas, cv::RNG::UNIFORM, cv::Scalar(20, 90, 30), cv::Scalar(70, 170, 90));
  if (trail) {
    const Trapezoid t = trail->shifted(kPad);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < canvas.cols; ++x)
        if (t.contains(x + 0.5, y + 0.5, size.height)) {
          const int grain = rng.uniform(-4, 5);
          canvas.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<std::uint8_t>(110 + grain),
                                                 cv::saturate_cast<std::uint8_t>(150 + grain),
                                                 cv::saturate_cast<std::uint8_t>(190 + grain));
        }
  }
  return canvas(cv::Rect(kPad - shift_x, 0, size.width, size.height)).clone();
}

// A two-track trail: grass_scene's trail with the grass left in its median (a second trapezoid
// inside it): the two wheel tracks of a forest road.
inline cv::Mat two_track_scene(cv::Size size, std::uint32_t seed, const Trapezoid& trail,
                               const Trapezoid& median) {
  cv::Mat frame = grass_scene(size, seed, &trail);
  const cv::Mat grass = grass_scene(size, seed);
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x)
      if (median.contains(x + 0.5, y + 0.5, frame.rows))
        frame.at<cv::Vec3b>(y, x) = grass.at<cv::Vec3b>(y, x);
  return frame;
}

// Intersection over union of two CV_8U masks (0 when both are empty).
inline double iou(const cv::Mat& a, const cv::Mat& b) {
  const int joint = cv::countNonZero(a | b);
  return joint > 0 ? static_cast<double>(cv::countNonZero(a & b)) / joint : 0.0;
}

}  // namespace trailswarm::testing_maps
