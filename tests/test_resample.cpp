// The resampling kernels against plain scalar references written here and, loosely, against the
// OpenCV calls they replace (cv::pyrDown, cv::resize INTER_AREA / INTER_LINEAR).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernels/resample_kernels.hpp"
#include "kernels/simd.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

double max_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat da, db;
  a.convertTo(da, CV_64F);
  b.convertTo(db, CV_64F);
  return cv::norm(da, db, cv::NORM_INF);
}

cv::Mat pyr_down(const cv::Mat& src) {
  cv::Mat dst((src.rows + 1) / 2, (src.cols + 1) / 2, CV_32F);
  std::vector<float> scratch(src.cols);
  kernels::pyr_down(view(src), scratch.data(), span(dst));
  return dst;
}

// [1 4 6 4 1] in y, then in x, then / 256, with the kernel's order of operations: equal bits.
cv::Mat reference_pyr_down(const cv::Mat& src) {
  auto binomial = [](float a, float b, float c, float d, float e) {
    return a + e + 4.0f * (b + d) + 6.0f * c;
  };
  auto reflect = [](int i, int n) { return cv::borderInterpolate(i, n, cv::BORDER_REFLECT_101); };
  const int w = src.cols, h = src.rows, dw = (w + 1) / 2, dh = (h + 1) / 2;
  cv::Mat columns(dh, w, CV_32F), dst(dh, dw, CV_32F);
  for (int y = 0; y < dh; ++y)
    for (int x = 0; x < w; ++x) {
      auto at = [&](int i) { return src.at<float>(reflect(2 * y + i, h), x); };
      columns.at<float>(y, x) = binomial(at(-2), at(-1), at(0), at(1), at(2));
    }
  for (int y = 0; y < dh; ++y)
    for (int x = 0; x < dw; ++x) {
      auto at = [&](int i) { return columns.at<float>(y, reflect(2 * x + i, w)); };
      dst.at<float>(y, x) = binomial(at(-2), at(-1), at(0), at(1), at(2)) * (1.0f / 256);
    }
  return dst;
}

TEST(Resample, Reflect101MatchesOpenCv) {
  for (int n = 1; n <= 6; ++n)
    for (int i = -12; i < n + 12; ++i)
      EXPECT_EQ(kernels::reflect101(i, n), cv::borderInterpolate(i, n, cv::BORDER_REFLECT_101))
          << i << " in " << n;
}

TEST(Resample, PyrDownEqualsTheReferenceAndNearlyOpenCv) {
  for (cv::Size size : {cv::Size(1, 1), cv::Size(2, 3), cv::Size(3, 2), cv::Size(5, 4),
                        cv::Size(6, 7), cv::Size(37, 23), cv::Size(64, 48), cv::Size(53, 37)}) {
    const cv::Mat src = testing_maps::noise(size.width, size.height, 7);
    const cv::Mat ours = pyr_down(src);
    EXPECT_EQ(testing_maps::count_different_bits(ours, reference_pyr_down(src)), 0) << size;
    cv::Mat theirs;
    cv::pyrDown(src, theirs, ours.size());
    EXPECT_LT(max_difference(ours, theirs), 1e-6) << size;
  }
}

// Per axis: the (source pixel, weight) pairs of output pixel i, straight from the definitions
// (area: the overlap of pixel j with [i s, (i+1) s) over s; bilinear: pixel centres, edges
// repeated).
std::vector<std::pair<int, double>> reference_taps(int i, int in, int out) {
  std::vector<std::pair<int, double>> taps;
  const double s = static_cast<double>(in) / out;
  if (in > out) {
    for (int j = 0; j < in; ++j) {
      const double overlap = std::min<double>(j + 1, (i + 1) * s) - std::max<double>(j, i * s);
      if (overlap > 0) taps.emplace_back(j, overlap / s);
    }
  } else {
    const double f = std::clamp((i + 0.5) * s - 0.5, 0.0, in - 1.0);
    const int j = static_cast<int>(f);
    taps.emplace_back(j, 1 - (f - j));
    if (f > j) taps.emplace_back(j + 1, f - j);
  }
  return taps;
}

cv::Mat reference_resample(const cv::Mat& src, cv::Size size) {
  const int channels = src.channels();
  cv::Mat d;
  src.convertTo(d, CV_64F);
  cv::Mat out(size, CV_64FC(channels), cv::Scalar::all(0));
  std::vector<std::vector<std::pair<int, double>>> columns;
  for (int x = 0; x < size.width; ++x) columns.push_back(reference_taps(x, src.cols, size.width));
  for (int y = 0; y < size.height; ++y)
    for (const auto& [j, wy] : reference_taps(y, src.rows, size.height))
      for (int x = 0; x < size.width; ++x)
        for (const auto& [i, wx] : columns[x])
          for (int c = 0; c < channels; ++c)
            out.ptr<double>(y)[x * channels + c] += wy * wx * d.ptr<double>(j)[i * channels + c];
  return out;
}

cv::Mat resample(const cv::Mat& src, const kernels::Resampling& r) {
  const cv::Size size(r.x.out_size / src.channels(), r.y.out_size);
  std::vector<float> scratch(r.scratch_size());
  cv::Mat out(size, src.type());
  if (src.depth() == CV_32F)
    kernels::resample(view(src), r, scratch.data(), span(out));
  else
    kernels::resample(byte_view(src), r, scratch.data(), byte_span(out));
  return out;
}

cv::Mat resample(const cv::Mat& src, cv::Size size) {
  return resample(
      src, kernels::make_resampling(src.cols, src.rows, size.width, size.height, src.channels()));
}

struct Case {
  cv::Size from, to;
};
// Integer and non-integer factors, odd and even sizes, growing, shrinking and mixed.
const Case kCases[] = {{{20, 15}, {160, 120}}, {{21, 15}, {160, 121}}, {{160, 120}, {40, 30}},
                       {{100, 75}, {40, 30}},  {{37, 23}, {16, 11}},   {{53, 37}, {53, 37}},
                       {{50, 20}, {31, 45}},   {{3, 2}, {7, 5}}};

TEST(Resample, FloatPlanesMatchTheReference) {
  for (const Case& c : kCases) {
    const cv::Mat src = testing_maps::noise(c.from.width, c.from.height, 11);
    const cv::Mat ours = resample(src, c.to);
    EXPECT_LT(max_difference(ours, reference_resample(src, c.to)), 2e-6) << c.from << c.to;
    const bool shrinking = c.from.width >= c.to.width && c.from.height >= c.to.height;
    const bool growing = c.from.width <= c.to.width && c.from.height <= c.to.height;
    if (!shrinking && !growing) continue;  // OpenCV has no per-axis choice
    cv::Mat theirs;
    cv::resize(src, theirs, c.to, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
    EXPECT_LT(max_difference(ours, theirs), 1e-5) << c.from << c.to;
  }
}

TEST(Resample, BgrImagesMatchTheReferenceRounded) {
  const Case frames[] = {{{1280, 720}, {640, 480}}, {{333, 250}, {160, 120}},
                         {{640, 480}, {160, 120}},  {{320, 240}, {640, 480}},
                         {{1000, 300}, {640, 480}}, {{17, 9}, {5, 4}}};
  for (const Case& c : frames) {
    const cv::Mat src = testing_maps::textured_bgr(c.from.width, c.from.height, 5);
    const cv::Mat ours = resample(src, c.to);
    cv::Mat reference;
    reference_resample(src, c.to).convertTo(reference, CV_8UC3);  // rounded, saturated
    EXPECT_LE(max_difference(ours, reference), 1.0) << c.from << c.to;
    const bool shrinking = c.from.width >= c.to.width && c.from.height >= c.to.height;
    const bool growing = c.from.width <= c.to.width && c.from.height <= c.to.height;
    if (!shrinking && !growing) continue;
    cv::Mat theirs;
    cv::resize(src, theirs, c.to, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
    EXPECT_LE(max_difference(ours, theirs), 1.0) << c.from << c.to;
  }
}

// Integer shrinking factors (and the identity) and doubling, of one- and three-channel rows,
// take the x pass without gathers; it must give the gather path's bits, whether the height
// shrinks, stays or grows.
TEST(Resample, GatherFreeRowsGiveTheGatherPathsBits) {
  const cv::Mat plane = testing_maps::noise(173, 41, 3);
  const cv::Mat image = testing_maps::textured_bgr(173, 41, 4);
  for (const cv::Mat* src : {&plane, &image})
    for (int height : {13, 41, 60}) {
      auto expect_same_bits = [&](int width, int to_width, const char* what) {
        kernels::Resampling r =
            kernels::make_resampling(width, src->rows, to_width, height, src->channels());
        const cv::Mat cropped = (*src)(cv::Rect(0, 0, width, src->rows));
        const cv::Mat fast = resample(cropped, r);
        r.x.factor = 0;
        r.x.doubles = false;
        EXPECT_EQ(testing_maps::count_different_bits(fast, resample(cropped, r)), 0)
            << what << " " << width << " to " << to_width << ", height " << height << ", "
            << src->channels() << " channels";
      };
      for (int factor = 1; factor <= 4; ++factor) {
        const int width = src->cols / factor;
        ASSERT_EQ(kernels::make_resampling(width * factor, 9, width, 9, 3).x.factor, factor);
        expect_same_bits(width * factor, width, "shrinking");
      }
      for (int width : {2, 3, 5, 86}) {
        ASSERT_TRUE(kernels::make_resampling(width, 9, 2 * width, 9, 3).x.doubles) << width;
        expect_same_bits(width, 2 * width, "doubling");
      }
    }
}

// Other factors (YCOR's 1024 pixels wide to 640, eval's 576-pixel sway views to 640, odd
// sizes, up to 5 taps) take the x pass a window of source pixels at a time, with lane
// permutations instead of gathers: on every target, the gather path's bits.
TEST(Resample, WindowedRowsGiveTheGatherPathsBits) {
  const cv::Mat plane = testing_maps::noise(1024, 9, 5);
  const cv::Mat image = testing_maps::textured_bgr(1024, 9, 6);
  const std::array<int, 2> widths[] = {{1024, 640}, {576, 640}, {173, 100}, {41, 37},
                                       {333, 160},  {640, 200}, {17, 40},   {23, 5}};
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    for (const cv::Mat* src : {&plane, &image})
      for (const auto [width, to_width] : widths)
        for (int height : {4, 9, 13}) {
          kernels::Resampling r =
              kernels::make_resampling(width, src->rows, to_width, height, src->channels());
          ASSERT_FALSE(r.x.windows.empty()) << width << " to " << to_width;
          const cv::Mat cropped = (*src)(cv::Rect(0, 0, width, src->rows));
          const cv::Mat windowed = resample(cropped, r);
          r.x.windows.clear();
          EXPECT_EQ(testing_maps::count_different_bits(windowed, resample(cropped, r)), 0)
              << target.name << ": " << width << " to " << to_width << ", height " << height << ", "
              << src->channels() << " channels";
        }
  }
  simd::force_target(0);
  // A window holds every tap of each of its outputs: none where the taps span more lanes.
  const kernels::ResampleAxis wide = kernels::make_resampling(640, 1, 100, 1, 1).x;
  ASSERT_EQ(wide.taps, 8);
  EXPECT_EQ(wide.window(4), nullptr);
  ASSERT_NE(wide.window(16), nullptr);
  EXPECT_EQ(kernels::make_resampling(10, 1, 7, 1, 1).x.window(16), nullptr);  // under a vector
}

// The motion stage's grey row: bit for bit the plain loop over each output's taps, with the grey
// level of each tap's pixel, for an integer factor (no gathers) and another factor (gathers).
TEST(Resample, GreyRowsEqualThePlainLoop) {
  const cv::Mat bgr = testing_maps::noise(3 * 120, 1, 31);
  for (int out : {30, 50}) {
    const kernels::ResampleAxis x = kernels::make_resampling(120, 1, out, 1, 1).x;
    std::vector<float> grey(120), ours(out);
    kernels::resample_grey_row(bgr.ptr<float>(), x, grey.data(), ours.data());
    for (int i = 0; i < out; ++i) {
      float plain = 0;
      for (int k = 0; k < x.taps; ++k) {
        const float* p = bgr.ptr<float>() + 3 * x.index[k * out + i];
        plain += x.weight[k * out + i] * (0.114f * p[0] + 0.587f * p[1] + 0.299f * p[2]);
      }
      EXPECT_EQ(ours[i], plain) << out << " outputs, " << i;
    }
  }
}

// The y pass of 8-bit rows to floats (the motion stage's grey pyramid base): on every target,
// bit for bit the plain loop it replaced, for whole factors, fractional ones (unused taps) and
// widths with vector tails.
TEST(Resample, ByteRowsEqualThePlainLoopOnEveryTarget) {
  for (const auto [width, in, out] :
       {std::array{3 * 37, 480, 240}, std::array{3 * 64, 1080, 480}, std::array{5, 7, 3}}) {
    cv::Mat bytes(in, width, CV_8U);
    cv::randu(bytes, 0, 256);
    const kernels::ResampleAxis y = kernels::make_resampling(1, in, 1, out, 1).y;
    for (const simd::Target& target : simd::available_targets()) {
      simd::force_target(target.bits);
      std::vector<float> ours(width);
      for (int j = 0; j < out; ++j) {
        kernels::resample_rows(byte_view(bytes), y, j, ours.data());
        for (int i = 0; i < width; ++i) {
          float plain = 0;
          for (int k = 0; k < y.taps; ++k) {
            const float weight = y.weight[k * out + j];
            if (weight != 0) plain += weight * bytes.at<std::uint8_t>(y.index[k * out + j], i);
          }
          ASSERT_EQ(ours[i], plain) << target.name << ", " << in << " to " << out << " rows, row "
                                    << j << ", element " << i;
        }
      }
    }
    simd::force_target(0);
  }
}

// Other factors take neither whole-pixel path (but a window, above).
TEST(Resample, OtherFactorsTakeNeitherWholePixelPath) {
  for (const kernels::Resampling& r :
       {kernels::make_resampling(100, 10, 40, 10, 3), kernels::make_resampling(40, 10, 100, 10, 1),
        kernels::make_resampling(640, 10, 128, 10, 1), kernels::make_resampling(40, 10, 120, 10, 3),
        kernels::make_resampling(96, 10, 48, 10, 2), kernels::make_resampling(48, 10, 96, 10, 2)})
    EXPECT_TRUE(r.x.factor == 0 && !r.x.doubles) << r.x.in_size << " to " << r.x.out_size;
  EXPECT_EQ(kernels::make_resampling(1920, 1080, 640, 480, 3).x.factor, 3);
  EXPECT_TRUE(kernels::make_resampling(320, 240, 640, 480, 3).x.doubles);
}

}  // namespace
}  // namespace trailswarm
