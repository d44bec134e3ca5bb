// Synthetic maps shared by the tests.
#pragma once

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

inline int count_different_bits(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous());
  int different = 0;
  const std::size_t n = a.total() * a.elemSize();
  for (std::size_t i = 0; i < n; ++i) different += a.data[i] != b.data[i];
  return different;
}

}  // namespace trailswarm::testing_maps
