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

}  // namespace trailswarm::testing_maps
