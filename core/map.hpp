// Planar float maps and the light views the kernels take. Storage is a cv::Mat (CV_32FC1,
// continuous) owned by a stage; kernels see only (pointer, size, stride) so they stay free of
// OpenCV and of ownership.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <opencv2/core.hpp>

namespace trailswarm {

template <typename T>
struct PlaneView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  // elements between rows

  T* row(int y) const { return data + y * stride; }
  T& at(int x, int y) const {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return data[y * stride + x];
  }
  bool contains(int x, int y) const { return x >= 0 && x < width && y >= 0 && y < height; }
  // A writable plane reads as a read-only one (in C++17 terms: the header is installed).
  template <typename U, std::enable_if_t<std::is_same_v<U, T> && !std::is_const_v<T>, int> = 0>
  operator PlaneView<const U>() const {
    return {data, width, height, stride};
  }
};

using MapView = PlaneView<const float>;
using MapSpan = PlaneView<float>;

inline MapView view(const cv::Mat& m) {
  assert(m.type() == CV_32FC1);
  return {m.ptr<float>(), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step1())};
}
inline MapSpan span(cv::Mat& m) {
  assert(m.type() == CV_32FC1);
  return {m.ptr<float>(), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step1())};
}

// 8-bit images (any channel count) as planes of interleaved elements: width = cols * channels.
inline PlaneView<const std::uint8_t> byte_view(const cv::Mat& m) {
  assert(m.depth() == CV_8U);
  return {m.ptr<std::uint8_t>(), m.cols * m.channels(), m.rows,
          static_cast<std::ptrdiff_t>(m.step1())};
}
inline PlaneView<std::uint8_t> byte_span(cv::Mat& m) {
  assert(m.depth() == CV_8U);
  return {m.ptr<std::uint8_t>(), m.cols * m.channels(), m.rows,
          static_cast<std::ptrdiff_t>(m.step1())};
}

// Sets every element of an 8-bit image to value (cv::Mat::setTo allocates a scalar buffer).
inline void fill_bytes(cv::Mat& m, std::uint8_t value) {
  assert(m.depth() == CV_8U);
  for (int y = 0; y < m.rows; ++y)
    std::fill_n(m.ptr<std::uint8_t>(y), static_cast<std::size_t>(m.cols) * m.channels(), value);
}

}  // namespace trailswarm
