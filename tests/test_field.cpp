// Stage E: the dynamic neural field (spec section 5): its kernels against plain 2-D
// convolution, its dynamics on zero and constant input, and the motion-compensating warp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kernels/field_kernels.hpp"
#include "kernels/simd.hpp"
#include "pipeline/field.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

TEST(GaussianTaps, SumToOneAndAreSymmetric) {
  for (float sigma : {0.3f, 1.0f, 2.5f, 4.0f, 9.6f}) {
    const std::vector<float> taps = kernels::gaussian_taps(sigma);
    const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
    ASSERT_EQ(taps.size(), static_cast<std::size_t>(2 * radius + 1)) << sigma;
    EXPECT_NEAR(std::accumulate(taps.begin(), taps.end(), 0.0), 1.0, 1e-6) << sigma;
    for (int i = 0; i < radius; ++i) {
      EXPECT_EQ(taps[i], taps[taps.size() - 1 - i]) << sigma;
      EXPECT_LT(taps[i], taps[i + 1]) << sigma;  // rising towards the centre
    }
    // Ratio of neighbouring taps is the Gaussian's.
    EXPECT_NEAR(taps[radius + 1] / taps[radius], std::exp(-0.5 / (sigma * sigma)), 1e-5) << sigma;
  }
}

// out(x,y) = sum_{i,j} t_i t_j in(x+i, y+j), zero outside the map: the plain 2-D convolution.
cv::Mat direct_convolution(const cv::Mat& in, const std::vector<float>& taps) {
  const int r = static_cast<int>(taps.size() / 2);
  cv::Mat out(in.size(), CV_32F);
  for (int y = 0; y < in.rows; ++y)
    for (int x = 0; x < in.cols; ++x) {
      double acc = 0;
      for (int j = -r; j <= r; ++j)
        for (int i = -r; i <= r; ++i) {
          const int px = x + i, py = y + j;
          if (px < 0 || px >= in.cols || py < 0 || py >= in.rows) continue;
          acc += static_cast<double>(taps[i + r]) * taps[j + r] * in.at<float>(py, px);
        }
      out.at<float>(y, x) = static_cast<float>(acc);
    }
  return out;
}

TEST(SeparableConvolve, MatchesDirectConvolutionWithZeroPadding) {
  const cv::Mat in = testing_maps::noise(41, 29, 7);
  // 2.5 px (radius 8) and 9.6 px (radius 29, wider than the map: every tap near a border
  // falls outside).
  for (float sigma : {1.0f, 2.5f, 9.6f}) {
    const std::vector<float> taps = kernels::gaussian_taps(sigma);
    kernels::ConvolutionScratch scratch(in.cols, in.rows, static_cast<int>(taps.size() / 2));
    cv::Mat out(in.size(), CV_32F);
    kernels::separable_convolve(view(in), taps, scratch, span(out));
    const cv::Mat expected = direct_convolution(in, taps);
    EXPECT_LT(cv::norm(out, expected, cv::NORM_INF), 1e-4) << "sigma " << sigma;
    // Zero padding: a corner gets less than the interior on a constant map.
    cv::Mat ones(in.size(), CV_32F, cv::Scalar(1));
    kernels::separable_convolve(view(ones), taps, scratch, span(out));
    EXPECT_LT(out.at<float>(0, 0), 0.6f) << sigma;
  }
}

// The two passes as plain loops in the kernel's order of operations (t_0 x_0, then + t_i (x_-i +
// x_+i) for i = 1..r; rows first), zero outside the map: what every output pixel must equal bit
// for bit, whether or not the kernel computed it.
cv::Mat plain_separable(const cv::Mat& in, const std::vector<float>& taps) {
  const int r = static_cast<int>(taps.size() / 2);
  const float* t = taps.data() + r;
  auto pass = [&](const cv::Mat& src, int dx, int dy) {
    auto at = [&](int x, int y) {
      return x < 0 || y < 0 || x >= src.cols || y >= src.rows ? 0.0f : src.at<float>(y, x);
    };
    cv::Mat dst(src.size(), CV_32F);
    for (int y = 0; y < src.rows; ++y)
      for (int x = 0; x < src.cols; ++x) {
        float acc = t[0] * at(x, y);
        for (int i = 1; i <= r; ++i)
          acc = acc + t[i] * (at(x - i * dx, y - i * dy) + at(x + i * dx, y + i * dy));
        dst.at<float>(y, x) = acc;
      }
    return dst;
  };
  return pass(pass(in, 1, 0), 0, 1);
}

// Only the box of non-zero inputs grown by the radius is computed: on sparse maps (a blob in the
// middle, at a corner, two far apart, a single -0, nothing) every pixel still has the plain
// sums' bits, on every SIMD target, and a scratch left from a dense map changes nothing.
TEST(SeparableConvolve, SparseMapsGiveThePlainSumsBitForBitOnEveryTarget) {
  const cv::Mat noise = testing_maps::noise(133, 90, 5);
  auto sparse = [&](std::vector<cv::Rect> blobs) {
    cv::Mat m = cv::Mat::zeros(noise.size(), CV_32F);
    for (const cv::Rect& b : blobs) noise(b).copyTo(m(b));
    return m;
  };
  cv::Mat negative_zero = cv::Mat::zeros(noise.size(), CV_32F);
  negative_zero.at<float>(40, 70) = -0.0f;
  const std::vector<cv::Mat> maps = {sparse({{60, 40, 9, 7}}),
                                     sparse({{0, 0, 5, 4}}),
                                     sparse({{126, 83, 7, 7}}),
                                     sparse({{3, 70, 4, 3}, {120, 2, 6, 5}}),
                                     sparse({{50, 44, 1, 1}}),
                                     negative_zero,
                                     cv::Mat::zeros(noise.size(), CV_32F),
                                     noise};
  const std::vector<simd::Target> targets = simd::available_targets();
  ASSERT_GE(targets.size(), 2u);
  for (float sigma : {2.0f, 9.6f}) {  // radius 6 and 29 (wider than a blob's distance to a border)
    const std::vector<float> taps = kernels::gaussian_taps(sigma);
    for (const simd::Target& target : targets) {
      simd::force_target(target.bits);
      kernels::ConvolutionScratch scratch(133, 90, 29);
      cv::Mat out(noise.size(), CV_32F, cv::Scalar(7));
      kernels::separable_convolve(view(noise), taps, scratch, span(out));  // dense first
      for (std::size_t i = 0; i < maps.size(); ++i) {
        kernels::separable_convolve(view(maps[i]), taps, scratch, span(out));
        EXPECT_EQ(testing_maps::count_different_bits(out, plain_separable(maps[i], taps)), 0)
            << "map " << i << ", sigma " << sigma << ", " << target.name;
      }
    }
  }
  simd::force_target(0);
  // Why only non-negative taps: with a negative one, +0 inputs could sum to -0.
  kernels::ConvolutionScratch scratch(133, 90, 1);
  cv::Mat out(noise.size(), CV_32F);
  EXPECT_THROW(kernels::separable_convolve(view(noise), {-0.25f, 1.5f, -0.25f}, scratch, span(out)),
               std::invalid_argument);
}

TEST(SeparableConvolve, RefusesAScratchTooSmallForTheMapOrTaps) {
  const cv::Mat in = testing_maps::noise(40, 30, 9);
  cv::Mat out(in.size(), CV_32F);
  const std::vector<float> taps = kernels::gaussian_taps(2.0f);  // radius 6
  kernels::ConvolutionScratch narrow(39, 30, 6), shallow(40, 29, 6), short_taps(40, 30, 5);
  for (auto* scratch : {&narrow, &shallow, &short_taps})
    EXPECT_THROW(kernels::separable_convolve(view(in), taps, *scratch, span(out)),
                 std::invalid_argument);
  kernels::ConvolutionScratch enough(40, 30, 6);
  EXPECT_NO_THROW(kernels::separable_convolve(view(in), taps, enough, span(out)));
}

// The column pass loads whole vectors from the scratch rows: they start on a cache line, with
// sizes that leave the heap unaligned between them.
TEST(SeparableConvolve, ScratchRowsStartOnACacheLine) {
  for (int width : {1, 13, 160})
    for (int radius : {1, 5}) {
      const kernels::ConvolutionScratch scratch(width, 7, radius);
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(scratch.row.data()) % kCacheLine, 0u) << width;
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(scratch.rows.data()) % kCacheLine, 0u) << width;
    }
}

TEST(SeparableConvolve, WorksOnRoiViewsWithAStride) {
  const cv::Mat big = testing_maps::noise(60, 50, 8);
  const cv::Mat roi = big(cv::Rect(5, 7, 30, 25));
  const std::vector<float> taps = kernels::gaussian_taps(2.0f);
  kernels::ConvolutionScratch scratch(roi.cols, roi.rows, static_cast<int>(taps.size() / 2));
  cv::Mat out_big = cv::Mat::zeros(50, 60, CV_32F);
  cv::Mat out = out_big(cv::Rect(10, 3, 30, 25));
  kernels::separable_convolve(view(roi), taps, scratch, span(out));
  EXPECT_LT(cv::norm(out, direct_convolution(roi.clone(), taps), cv::NORM_INF), 1e-4);
}

// Zero input with the default resting level: if h_rest = 0, U stays exactly 0; if h_rest < 0
// (the tuned default), U relaxes towards h_rest, never rises above 0, and F stays exactly 0.
TEST(NeuralField, ZeroInputWithTheDefaultRestingLevel) {
  const Config config;
  ASSERT_LE(config.field.resting_level, 0.0f);
  NeuralField field(config, 160, 120);
  const cv::Mat zero = cv::Mat::zeros(120, 160, CV_32F);
  for (int frame = 0; frame < 20; ++frame) field.update(zero);
  double lo, hi;
  cv::minMaxLoc(field.potential(), &lo, &hi);
  if (config.field.resting_level == 0.0f) {
    EXPECT_EQ(cv::countNonZero(field.potential()), 0);
  } else {
    EXPECT_LE(hi, 0.0);
    EXPECT_LT(lo, 0.5 * config.field.resting_level);  // it relaxed towards h_rest
  }
  cv::Mat f;
  field.activation(f);
  EXPECT_EQ(cv::countNonZero(f), 0);
}

TEST(NeuralField, ZeroInputAndZeroRestingLevelKeepThePotentialExactlyZero) {
  Config config;
  config.field.resting_level = 0.0f;
  NeuralField field(config, 160, 120);
  const cv::Mat zero = cv::Mat::zeros(120, 160, CV_32F);
  for (int frame = 0; frame < 20; ++frame) field.update(zero);
  EXPECT_EQ(cv::countNonZero(field.potential()), 0);
}

TEST(NeuralField, NegativeRestingLevelRelaxesTowardsIt) {
  Config config;
  config.field.resting_level = -0.3f;
  NeuralField field(config, 160, 120);
  const cv::Mat zero = cv::Mat::zeros(120, 160, CV_32F);
  for (int frame = 0; frame < 100; ++frame) field.update(zero);
  // With F = 0 the lateral term vanishes: U -> h_rest exactly in the limit.
  double lo, hi;
  cv::minMaxLoc(field.potential(), &lo, &hi);
  EXPECT_NEAR(lo, -0.3, 1e-4);
  EXPECT_NEAR(hi, -0.3, 1e-4);
  cv::Mat f;
  field.activation(f);
  EXPECT_EQ(cv::countNonZero(f), 0);
}

double max_change(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_INF);
}

TEST(NeuralField, ConstantInputConverges) {
  for (float input : {0.3f, 1.0f}) {
    Config config;
    NeuralField field(config, 160, 120);
    const cv::Mat s(120, 160, CV_32F, cv::Scalar(input));
    cv::Mat previous, f;
    field.activation(previous);
    double change = 1;
    for (int frame = 0; frame < 300; ++frame) {
      field.update(s);
      field.activation(f);
      double lo, hi;
      cv::minMaxLoc(f, &lo, &hi);
      ASSERT_GE(lo, 0.0);
      ASSERT_LE(hi, 1.0);
      change = max_change(f, previous);
      f.copyTo(previous);
    }
    EXPECT_LT(change, 1e-4) << "input " << input;
    EXPECT_GT(cv::mean(f)[0], 0.05) << "input " << input;  // the field did respond
  }
}

TEST(NeuralField, LocalisedInputRaisesTheFieldThere) {
  Config config;
  NeuralField field(config, 160, 120);
  cv::Mat s = cv::Mat::zeros(120, 160, CV_32F);
  cv::circle(s, cv::Point(50, 70), 8, cv::Scalar(1), cv::FILLED);
  for (int frame = 0; frame < 30; ++frame) field.update(s);
  cv::Mat f;
  field.activation(f);
  EXPECT_GT(f.at<float>(70, 50), 0.5f);
  EXPECT_LT(f.at<float>(20, 140), 0.01f);
}

// field.input_blur spreads S before it drives the field: a thin line of input lights a band.
TEST(NeuralField, InputBlurSpreadsTheInput) {
  cv::Mat s = cv::Mat::zeros(120, 160, CV_32F);
  s.col(80).setTo(1.0f);
  auto width_above_half = [&](float blur) {
    Config config;
    config.field.input_blur = blur;
    NeuralField field(config, 160, 120);
    for (int frame = 0; frame < 30; ++frame) field.update(s);
    cv::Mat f;
    field.activation(f);
    return cv::countNonZero(f.row(60) > 0.5f);
  };
  const int sharp = width_above_half(0.0f), blurred = width_above_half(0.03f);
  EXPECT_GT(blurred, sharp + 4) << sharp << " " << blurred;
  // Without evidence the normalised input is zero whatever the saliency.
  Config config;
  NeuralField field(config, 160, 120);
  for (int frame = 0; frame < 30; ++frame) field.update(s, 0.0f);
  cv::Mat f;
  field.activation(f);
  EXPECT_EQ(cv::countNonZero(f), 0);
}

// A field with a Gaussian-ish bump of U around (x, y), by driving it with a disc.
NeuralField bump_field(const Config& config, cv::Point centre, float background = 0.0f) {
  NeuralField field(config, 160, 120);
  cv::Mat s(120, 160, CV_32F, cv::Scalar(background));
  cv::circle(s, centre, 6, cv::Scalar(1), cv::FILLED);
  for (int frame = 0; frame < 10; ++frame) field.update(s);
  return field;
}

cv::Point peak(const cv::Mat& m) {
  cv::Point at;
  cv::minMaxLoc(m, nullptr, nullptr, nullptr, &at);
  return at;
}

// The vectorised coordinates are exactly the scalar formula, summed in the same order.
TEST(ProjectRow, EqualsThePlainFormulaBitForBit) {
  const cv::Matx33d h(0.98, -0.03, 4.75, 0.021, 1.02, -1.5, -3e-4, 2e-4, 1.0);
  for (int y : {0, 7, 119}) {
    std::vector<double> sx(157), sy(157);
    kernels::project_row(h, y, 157, sx.data(), sy.data());
    for (int x = 0; x < 157; ++x) {
      const double z = h(2, 0) * x + h(2, 1) * y + h(2, 2);
      EXPECT_EQ(sx[x], (h(0, 0) * x + h(0, 1) * y + h(0, 2)) / z) << x << ", " << y;
      EXPECT_EQ(sy[x], (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / z) << x << ", " << y;
    }
  }
}

TEST(NeuralField, IdentityWarpIsBitIdentical) {
  const Config config;
  NeuralField field = bump_field(config, {60, 50}, 0.2f);
  const cv::Mat before = field.potential().clone();
  ASSERT_GT(cv::countNonZero(before), 0);
  field.warp(cv::Matx33d::eye());
  EXPECT_EQ(testing_maps::count_different_bits(field.potential(), before), 0);
}

TEST(NeuralField, TranslationMovesTheBlobAndFillsFromOutsideWithZero) {
  const Config config;
  NeuralField field = bump_field(config, {60, 50}, 0.2f);  // background keeps U > 0 at borders
  const cv::Mat before = field.potential().clone();
  ASSERT_GT(cv::countNonZero(before.col(0)), 0);
  const cv::Point peak_before = peak(before);
  // previous -> current: content moves 3 px right (and 2 px up).
  field.warp(cv::Matx33d(1, 0, 3, 0, 1, -2, 0, 0, 1));
  const cv::Mat& after = field.potential();
  EXPECT_EQ(peak(after), peak_before + cv::Point(3, -2));
  // Cells whose source lies outside the map: the 3 leftmost columns and the 2 bottom rows.
  EXPECT_EQ(cv::countNonZero(after.colRange(0, 3)), 0);
  EXPECT_EQ(cv::countNonZero(after.rowRange(118, 120)), 0);
  // Everything else is the old potential, shifted.
  const cv::Mat moved = after(cv::Rect(3, 0, 157, 118));
  const cv::Mat source = before(cv::Rect(0, 2, 157, 118));
  EXPECT_LT(cv::norm(moved, source, cv::NORM_INF), 1e-6);
}

}  // namespace
}  // namespace trailswarm
