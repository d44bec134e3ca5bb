// Stage T, the trail model (pipeline/trail_model.hpp): its kernels bit for bit against plain
// references.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "kernels/trail_kernels.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

// ---------------------------------------------------------------------------------------------
// Kernels

// A map of small integers in [-range, range] (exact in float: sums and quarter fractions of
// them carry no rounding), or of arbitrary floats.
cv::Mat integer_map(int w, int h, int range, std::uint32_t seed) {
  cv::Mat m(h, w, CV_32F);
  cv::RNG rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<float>(y, x) = static_cast<float>(rng.uniform(-range, range + 1));
  return m;
}

std::vector<float> prefix_sums(const cv::Mat& m) {
  std::vector<float> prefix(static_cast<std::size_t>(m.cols + 1) * m.rows);
  kernels::row_prefix_sums(view(m), prefix.data());
  return prefix;
}

TEST(TrailKernels, RowPrefixSumsEqualAPlainLoopInTheSameOrder) {
  // Odd sizes, a single column, and a view into a wider map (its stride is not its width).
  const cv::Mat wide = testing_maps::noise(71, 9, 3) * 200 - 100;
  for (const cv::Mat& m : {cv::Mat(testing_maps::noise(37, 5, 1) * 1000 - 500),
                           cv::Mat(testing_maps::noise(1, 4, 2)), wide(cv::Rect(13, 2, 29, 6))}) {
    const std::vector<float> prefix = prefix_sums(m);
    for (int y = 0; y < m.rows; ++y) {
      float sum = 0;  // float, left to right: the kernel's order
      ASSERT_EQ(prefix[static_cast<std::size_t>(y) * (m.cols + 1)], 0.0f);
      for (int x = 0; x < m.cols; ++x) {
        sum += m.at<float>(y, x);
        const float entry = prefix[static_cast<std::size_t>(y) * (m.cols + 1) + x + 1];
        ASSERT_EQ(std::memcmp(&entry, &sum, sizeof sum), 0) << m.size() << " at " << x << ", " << y;
      }
    }
  }
}

TEST(TrailKernels, SpanSumIsZeroForAnEmptyOrReversedSpan) {
  const cv::Mat m = integer_map(9, 1, 5, 4);
  const std::vector<float> prefix = prefix_sums(m);
  for (const auto& [l, r] : {std::pair{3.0f, 3.0f}, std::pair{4.5f, 2.25f}, std::pair{9.0f, 0.0f},
                             std::pair{-2.0f, -3.0f}, std::pair{12.0f, 11.0f}}) {
    const float s = kernels::span_sum(prefix.data(), 9, l, r);
    EXPECT_EQ(std::memcmp(&s, "\0\0\0\0", sizeof s), 0) << "[" << l << ", " << r << "): " << s;
  }
}

TEST(TrailKernels, SpanSumOfTheWholeRowIsTheRowSumAndClipsToTheRow) {
  const cv::Mat m = testing_maps::noise(23, 1, 5) * 10 - 3;
  const std::vector<float> prefix = prefix_sums(m);
  float row_sum = 0;
  for (int x = 0; x < 23; ++x) row_sum += m.at<float>(0, x);
  EXPECT_EQ(kernels::span_sum(prefix.data(), 23, 0, 23), row_sum);
  EXPECT_EQ(kernels::span_sum(prefix.data(), 23, -7.5f, 40), row_sum);
  for (const float x : {0.0f, 1.0f, 6.25f, 11.5f, 22.75f, 23.0f}) {
    EXPECT_EQ(kernels::span_sum(prefix.data(), 23, -3.25f, x),
              kernels::span_sum(prefix.data(), 23, 0, x))
        << x;
    EXPECT_EQ(kernels::span_sum(prefix.data(), 23, x, 30.5f),
              kernels::span_sum(prefix.data(), 23, x, 23))
        << x;
  }
}

// Pixel x covers [x, x + 1): the span's sum is the integral of the piecewise constant row,
// linear in a fractional edge. On small integers and quarter-pixel edges every step is exact,
// so the kernel must equal the exact integral.
TEST(TrailKernels, SpanSumIsTheIntegralOfThePiecewiseConstantRow) {
  const int w = 11;
  const cv::Mat m = integer_map(w, 1, 6, 6);
  const std::vector<float> prefix = prefix_sums(m);
  auto integral = [&](double l, double r) {
    double sum = 0;
    for (int x = 0; x < w; ++x)
      sum += m.at<float>(0, x) * std::max(0.0, std::min(r, x + 1.0) - std::max(l, double(x)));
    return sum;
  };
  for (int li = -8; li <= 4 * w + 8; ++li)
    for (int ri = li + 1; ri <= 4 * w + 8; ++ri) {
      const float l = li / 4.0f, r = ri / 4.0f;
      ASSERT_EQ(static_cast<double>(kernels::span_sum(prefix.data(), w, l, r)), integral(l, r))
          << "[" << l << ", " << r << ")";
    }
  // Between quarter pixels too (not exact: within rounding of the prefix entries).
  const cv::Mat f = testing_maps::noise(w, 1, 7) * 4 - 1;
  const std::vector<float> fp = prefix_sums(f);
  for (int x = 0; x < w; ++x)
    for (const float t : {0.1f, 0.3f, 0.7f, 0.9f}) {
      const double expected = fp[x] + static_cast<double>(t) * f.at<float>(0, x);
      EXPECT_NEAR(kernels::span_sum(fp.data(), w, 0, x + t), expected, 1e-5) << x << " + " << t;
    }
}

// refine_edge's problem, solved by trying every offset sequence: the total of a sequence is
// accumulated in the kernel's order (row 0's gain, then per row: minus the step, plus the gain).
struct EdgeProblem {
  std::vector<float> prefix, initial;
  int w = 0, n = 0, radius = 0, max_step = 1;
  float step_cost = 0, offset_cost = 0, sign = 1;

  float gain(int k, int offset) const {
    const float* row = prefix.data() + static_cast<std::size_t>(k) * (w + 1);
    return sign * kernels::span_sum(row, w, 0, initial[k] + static_cast<float>(offset)) -
           offset_cost * static_cast<float>(std::abs(offset));
  }
  float total(const std::vector<int>& offsets) const {
    float t = gain(0, offsets[0]);
    for (int k = 1; k < n; ++k)
      t = t - step_cost * static_cast<float>(std::abs(offsets[k] - offsets[k - 1])) +
          gain(k, offsets[k]);
    return t;
  }
  // The best sequence; ties: the lowest offset of the last row, then of each row before it (the
  // order in which the kernel's backtrack meets them).
  std::vector<int> brute_force() const {
    std::vector<int> offsets(n, -radius), best;
    float best_total = -std::numeric_limits<float>::infinity();
    auto reverse_less = [&](const std::vector<int>& a, const std::vector<int>& b) {
      for (int k = n - 1; k >= 0; --k)
        if (a[k] != b[k]) return a[k] < b[k];
      return false;
    };
    while (true) {
      bool allowed = true;
      for (int k = 1; k < n; ++k) allowed &= std::abs(offsets[k] - offsets[k - 1]) <= max_step;
      if (allowed) {
        const float t = total(offsets);
        if (t > best_total || (t == best_total && reverse_less(offsets, best))) {
          best_total = t;
          best = offsets;
        }
      }
      int k = 0;
      while (k < n && offsets[k] == radius) offsets[k++] = -radius;
      if (k == n) return best;
      ++offsets[k];
    }
  }
  std::vector<int> kernel() const {
    const int states = 2 * radius + 1;
    std::vector<float> value(static_cast<std::size_t>(n) * states), refined(n, NAN);
    std::vector<int> choice(static_cast<std::size_t>(n) * states);
    kernels::refine_edge(prefix.data(), w, n, initial.data(), radius, max_step, step_cost,
                         offset_cost, sign, value.data(), choice.data(), refined.data());
    std::vector<int> offsets(n);
    for (int k = 0; k < n; ++k) {
      const float offset = refined[k] - initial[k];
      EXPECT_EQ(offset, std::round(offset)) << "row " << k << ": not a whole-pixel offset";
      offsets[k] = static_cast<int>(offset);
    }
    return offsets;
  }
};

std::string describe(const EdgeProblem& p) {
  std::ostringstream s;
  s << "n " << p.n << " radius " << p.radius << " max_step " << p.max_step << " sign " << p.sign
    << " costs " << p.step_cost << "/" << p.offset_cost << " initial";
  for (float e : p.initial) s << " " << e;
  return s.str();
}

TEST(TrailKernels, RefineEdgeFindsTheBestOffsetsOfABruteForceSearch) {
  cv::RNG rng(8);
  int cases = 0;
  for (int n = 1; n <= 5; ++n)
    for (int radius = 0; radius <= 2; ++radius)
      for (int max_step : {1, 2})
        for (float sign : {1.0f, -1.0f})
          for (int trial = 0; trial < 12; ++trial) {
            EdgeProblem p;
            p.w = 7;
            p.n = n;
            p.radius = radius;
            p.max_step = max_step;
            p.sign = sign;
            // Costs and edges in quarters, evidence in small integers (trial 0: all zero, every
            // sequence ties but for its costs): exact arithmetic, so ties are real ties.
            p.step_cost = rng.uniform(0, 5) / 4.0f;
            p.offset_cost = rng.uniform(0, 3) / 4.0f;
            p.prefix = prefix_sums(trial == 0 ? cv::Mat::zeros(n, p.w, CV_32F)
                                              : integer_map(p.w, n, 3, rng.next()));
            for (int k = 0; k < n; ++k) p.initial.push_back(rng.uniform(-6, 4 * p.w + 7) / 4.0f);
            const std::vector<int> expected = p.brute_force(), actual = p.kernel();
            ASSERT_EQ(p.total(actual), p.total(expected)) << describe(p);
            ASSERT_EQ(actual, expected) << describe(p);
            ++cases;
          }
  EXPECT_EQ(cases, 5 * 3 * 2 * 2 * 12);
}

TEST(TrailKernels, RefineEdgeWithoutEvidenceKeepsTheInitialEdgesOrTiesToTheLowestOffset) {
  EdgeProblem p;
  p.w = 9;
  p.n = 4;
  p.radius = 2;
  p.prefix = prefix_sums(cv::Mat::zeros(4, 9, CV_32F));
  p.initial = {2.0f, 3.5f, 4.0f, 5.25f};
  p.offset_cost = 0.25f;  // moving costs: stay
  EXPECT_EQ(p.kernel(), std::vector<int>(4, 0));
  p.offset_cost = 0;  // everything ties: the lowest offsets
  EXPECT_EQ(p.kernel(), std::vector<int>(4, -2));
  p.n = 0;  // no row: nothing written
  float untouched = 7;
  kernels::refine_edge(p.prefix.data(), p.w, 0, p.initial.data(), 2, 1, 0, 0, 1, nullptr, nullptr,
                       &untouched);
  EXPECT_EQ(untouched, 7);
}

// The documented level starts (trail_kernels.hpp): floor(4/3 log2(1 + v)), rounded.
constexpr float kLevelStarts[7] = {0.68f, 1.83f, 3.76f, 7.0f, 12.45f, 21.63f, 37.05f};

TEST(TrailKernels, LogLevelChangesExactlyAtEachBound) {
  EXPECT_EQ(kernels::log_level(0), 0);
  EXPECT_EQ(kernels::log_level(-1), 0);
  for (int k = 0; k < 7; ++k) {
    const float bound = kLevelStarts[k];
    EXPECT_EQ(kernels::log_level(bound), k + 1) << bound;
    EXPECT_EQ(kernels::log_level(std::nextafter(bound, 0.0f)), k) << bound;
    EXPECT_EQ(kernels::log_level(std::nextafter(bound, 100.0f)), k + 1) << bound;
    // The bound is the formula's, to within its rounding.
    EXPECT_NEAR(bound, std::exp2(0.75 * (k + 1)) - 1, 0.005 * bound) << k + 1;
  }
  EXPECT_EQ(kernels::log_level(1e6f), 7);
  EXPECT_EQ(kernels::log_level(std::numeric_limits<float>::infinity()), 7);
  // Non-decreasing, one level at a time.
  int previous = 0;
  for (float v = 0; v < 60; v += 0.01f) {
    const int level = kernels::log_level(v);
    ASSERT_TRUE(level == previous || level == previous + 1) << v;
    previous = level;
  }
}

TEST(TrailKernels, GreyAndSquareAreTheChannelMeanAndItsSquare) {
  // Every channel sum 0..765, split over the channels in two ways, then random pixels.
  std::vector<std::uint8_t> bgr;
  for (int sum = 0; sum <= 765; ++sum) {
    const int b = std::min(255, sum), g = std::min(255, sum - b), r = sum - b - g;
    for (const auto& p : {std::array{b, g, r}, std::array{r, b, g}})
      for (int c : p) bgr.push_back(static_cast<std::uint8_t>(c));
  }
  cv::RNG rng(9);
  for (int i = 0; i < 3000; ++i) bgr.push_back(static_cast<std::uint8_t>(rng.uniform(0, 256)));
  const int n = static_cast<int>(bgr.size() / 3);
  std::vector<float> grey(n + 1, -1), square(n + 1, -1);
  kernels::grey_and_square(bgr.data(), n, grey.data(), square.data());
  for (int i = 0; i < n; ++i) {
    const int sum = bgr[3 * i] + bgr[3 * i + 1] + bgr[3 * i + 2];
    const float expected = static_cast<float>(sum / 3.0);  // (correctly rounded: never a tie)
    ASSERT_EQ(grey[i], expected) << "pixel " << i << ", sum " << sum;
    ASSERT_EQ(square[i], expected * expected) << "pixel " << i << ", sum " << sum;
  }
  EXPECT_EQ(grey[n], -1);  // nothing past the n pixels
  EXPECT_EQ(square[n], -1);
}

}  // namespace
}  // namespace trailswarm
