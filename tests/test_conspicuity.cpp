// Stage A: the conspicuity maps C^I and C^C (spec section 3), and the element-wise kernels they
// are built from, checked on hand-computed pixels.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <ios>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kernels/map_kernels.hpp"
#include "pipeline/conspicuity.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

void expect_unit_map(const cv::Mat& m, const Config& config, const std::string& name) {
  ASSERT_EQ(m.type(), CV_32F) << name;
  ASSERT_EQ(m.size(), cv::Size(config.frame.map_width, config.frame.map_height)) << name;
  EXPECT_TRUE(cv::checkRange(m)) << name << " holds NaN or infinity";
  double lo, hi;
  cv::minMaxLoc(m, &lo, &hi);
  EXPECT_GE(lo, 0.0) << name;
  EXPECT_EQ(hi, 1.0) << name << ": max " << std::hexfloat << hi;
}

cv::Mat processing_frame(const Config& config, cv::Scalar colour) {
  return cv::Mat(config.frame.processing_height, config.frame.processing_width, CV_8UC3, colour);
}

TEST(ConspicuityStage, RandomColourImageGivesUnitMaps) {
  for (Normalisation n : {Normalisation::kItti, Normalisation::kMinMax}) {
    Config config;
    config.conspicuity.normalisation = n;
    ConspicuityStage stage(config);
    const cv::Mat bgr = testing_maps::textured_bgr(640, 480, 17);
    cv::Mat ci, cc;
    stage.compute(bgr, ci, cc);
    const std::string variant = n == Normalisation::kItti ? " (itti)" : " (minmax)";
    expect_unit_map(ci, config, "C^I" + variant);
    expect_unit_map(cc, config, "C^C" + variant);
  }
}

TEST(ConspicuityStage, WorksAtOtherMapSizes) {
  for (cv::Size map : {cv::Size(80, 60), cv::Size(320, 240)}) {
    Config config;
    config.frame.map_width = map.width;
    config.frame.map_height = map.height;
    ConspicuityStage stage(config);
    cv::Mat ci, cc;
    stage.compute(testing_maps::textured_bgr(640, 480, 4), ci, cc);
    expect_unit_map(ci, config, "C^I");
    expect_unit_map(cc, config, "C^C");
  }
}

// Level 0 is stored whole only when it is a centre level (otherwise it is a five-row ring).
TEST(ConspicuityStage, WorksWithTheFrameItselfAsACentreLevel) {
  Config config;
  config.conspicuity.centre_levels = {0, 2};
  config.conspicuity.surround_deltas = {2};
  ConspicuityStage stage(config);
  cv::Mat ci, cc;
  stage.compute(testing_maps::textured_bgr(640, 480, 5), ci, cc);
  expect_unit_map(ci, config, "C^I");
  expect_unit_map(cc, config, "C^C");
}

TEST(ConspicuityStage, ConstantImagesGiveAllZeroMaps) {
  const std::vector<cv::Scalar> colours = {{0, 0, 0},   {255, 255, 255}, {128, 128, 128},
                                           {0, 0, 255}, {30, 200, 90},   {3, 1, 2}};
  for (Normalisation n : {Normalisation::kItti, Normalisation::kMinMax}) {
    Config config;
    config.conspicuity.normalisation = n;
    ConspicuityStage stage(config);
    for (const cv::Scalar& colour : colours) {
      cv::Mat ci, cc;
      stage.compute(processing_frame(config, colour), ci, cc);
      ASSERT_EQ(ci.size(), cv::Size(160, 120));
      EXPECT_TRUE(cv::checkRange(ci)) << "C^I NaN for colour " << colour;
      EXPECT_TRUE(cv::checkRange(cc)) << "C^C NaN for colour " << colour;
      const char* variant = n == Normalisation::kItti ? "itti" : "minmax";
      EXPECT_EQ(cv::countNonZero(ci), 0) << "C^I for colour " << colour << ", " << variant
                                         << ", max " << cv::norm(ci, cv::NORM_INF);
      EXPECT_EQ(cv::countNonZero(cc), 0) << "C^C for colour " << colour << ", " << variant
                                         << ", max " << cv::norm(cc, cv::NORM_INF);
    }
  }
}

// Mean of the map over a rectangle given in processing pixels (scaled to the map).
double mean_over(const cv::Mat& map, cv::Rect processing, double scale) {
  const cv::Rect r(static_cast<int>(processing.x * scale), static_cast<int>(processing.y * scale),
                   static_cast<int>(processing.width * scale),
                   static_cast<int>(processing.height * scale));
  return cv::mean(map(r))[0];
}

TEST(ConspicuityStage, BrightSquareIsMoreConspicuousThanTheFarBackground) {
  for (Normalisation n : {Normalisation::kItti, Normalisation::kMinMax}) {
    Config config;
    config.conspicuity.normalisation = n;
    ConspicuityStage stage(config);
    cv::Mat bgr = processing_frame(config, cv::Scalar(20, 20, 20));
    const cv::Rect square(150, 230, 96, 96);
    bgr(square).setTo(cv::Scalar(235, 235, 235));
    cv::Mat ci, cc;
    stage.compute(bgr, ci, cc);
    EXPECT_TRUE(cv::checkRange(ci));
    const double on_square = mean_over(ci, square, 0.25);
    const double far = mean_over(ci, cv::Rect(480, 20, 140, 120), 0.25);  // top-right corner
    EXPECT_GT(on_square, 0.1) << "normalisation " << static_cast<int>(n);
    EXPECT_GT(on_square, 5 * far + 0.05) << "normalisation " << static_cast<int>(n);
  }
}

TEST(ConspicuityStage, RedPatchIsColourConspicuous) {
  Config config;
  ConspicuityStage stage(config);
  cv::Mat bgr = processing_frame(config, cv::Scalar(120, 120, 120));
  const cv::Rect patch(400, 100, 96, 96);
  bgr(patch).setTo(cv::Scalar(0, 0, 200));
  cv::Mat ci, cc;
  stage.compute(bgr, ci, cc);
  const double on_patch = mean_over(cc, patch, 0.25);
  const double far = mean_over(cc, cv::Rect(20, 300, 160, 160), 0.25);
  EXPECT_GT(on_patch, 0.1);
  EXPECT_GT(on_patch, 5 * far + 0.05);
}

// ---- kernels ----

TEST(MapKernels, MinMaxNormaliseOfAConstantMapIsZero) {
  cv::Mat m(7, 5, CV_32F, cv::Scalar(0.37));
  kernels::minmax_normalise(span(m));
  EXPECT_EQ(cv::countNonZero(m), 0);
  EXPECT_TRUE(cv::checkRange(m));
}

// Regression for the stage-level check "max == 1": for some ranges r, r * (1/r) rounds to
// 0.99999994 in float (r = 0.0010000004f is one), so the maximum must come out as exactly 1.
TEST(MapKernels, MinMaxNormaliseMapsTheMaximumToExactlyOne) {
  cv::Mat m = (cv::Mat_<float>(1, 3) << 0.0f, 0.0005f, 0.0010000004f);
  kernels::minmax_normalise(span(m));
  EXPECT_EQ(m.at<float>(0, 0), 0.0f);
  EXPECT_EQ(m.at<float>(0, 2), 1.0f) << std::hexfloat << m.at<float>(0, 2);
}

TEST(MapKernels, MinMaxNormaliseScalesToUnitInterval) {
  cv::Mat m = (cv::Mat_<float>(1, 4) << 2, 4, 6, 3);
  kernels::minmax_normalise(span(m));
  EXPECT_FLOAT_EQ(m.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 1), 0.5f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 2), 1.0f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 3), 0.25f);
}

TEST(MapKernels, IttiWeightOfASinglePeakIsOne) {
  cv::Mat m = cv::Mat::zeros(20, 20, CV_32F);
  m.at<float>(8, 5) = 1.0f;
  EXPECT_FLOAT_EQ(kernels::itti_weight(view(m), 0.1f), 1.0f);
  // A second peak below the threshold does not count.
  m.at<float>(15, 15) = 0.05f;
  EXPECT_FLOAT_EQ(kernels::itti_weight(view(m), 0.1f), 1.0f);
}

TEST(MapKernels, IttiWeightOfTwoEqualPeaksIsZero) {
  cv::Mat m = cv::Mat::zeros(20, 20, CV_32F);
  m.at<float>(3, 3) = 1.0f;
  m.at<float>(15, 12) = 1.0f;
  EXPECT_NEAR(kernels::itti_weight(view(m), 0.1f), 0.0f, 1e-7);
}

TEST(MapKernels, IttiWeightUsesTheMeanOfTheOtherMaxima) {
  // Global maximum 1; others 0.5 and 0.3 -> mean 0.4 -> (1 - 0.4)^2 = 0.36.
  cv::Mat m = cv::Mat::zeros(20, 20, CV_32F);
  m.at<float>(10, 10) = 1.0f;
  m.at<float>(2, 2) = 0.5f;
  m.at<float>(17, 3) = 0.3f;
  m.at<float>(10, 11) = 0.9f;  // a shoulder of the global peak, not a local maximum
  EXPECT_NEAR(kernels::itti_weight(view(m), 0.1f), 0.36f, 1e-6);
}

// Itti's N(.) weight exactly as the spec words it, pixel by pixel: the oracle for the kernel.
float reference_itti_weight(const cv::Mat& map, float threshold) {
  double sum = 0, global = -1;
  int count = 0;
  for (int y = 0; y < map.rows; ++y)
    for (int x = 0; x < map.cols; ++x) {
      const float v = map.at<float>(y, x);
      bool is_max = v > threshold;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= map.cols || ny >= map.rows) continue;
          const float n = map.at<float>(ny, nx);
          const bool before = dy < 0 || (dy == 0 && dx < 0);
          if (before ? n >= v : n > v) is_max = false;
        }
      if (!is_max) continue;
      sum += v;
      ++count;
      global = std::max(global, static_cast<double>(v));
    }
  if (count <= 1) return 1.0f;
  const double mean_others = (sum - global) / (count - 1);
  return static_cast<float>((1.0 - mean_others) * (1.0 - mean_others));
}

// Bit-identical to the oracle on quantised random maps (plateaus and ties everywhere), at
// sizes with no interior, one interior column, and rows longer than the kernel's chunk.
TEST(MapKernels, IttiWeightMatchesThePlainDefinition) {
  cv::RNG rng(11);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(2, 5), cv::Size(3, 3), cv::Size(7, 4),
                              cv::Size(300, 6), cv::Size(160, 120), cv::Size(517, 9)}) {
    for (int levels : {4, 16, 1000}) {
      cv::Mat quantised(size, CV_32S), map;
      rng.fill(quantised, cv::RNG::UNIFORM, 0, levels);
      quantised.convertTo(map, CV_32F, 1.0 / (levels - 1));
      EXPECT_EQ(kernels::itti_weight(view(map), 0.1f), reference_itti_weight(map, 0.1f))
          << size << ", " << levels << " levels";
    }
  }
}

TEST(MapKernels, CentreSurround) {
  const std::array<float, 3> centre = {0.5f, 0.2f, 0.0f};
  const std::array<float, 3> surround = {0.3f, 0.6f, -0.4f};
  std::array<float, 3> out{};
  float lo = INFINITY, hi = -INFINITY;
  kernels::centre_surround(centre.data(), surround.data(), -1.0f, out.data(), 3, lo, hi);
  EXPECT_NEAR(out[0], 0.2f, 1e-6);
  EXPECT_NEAR(out[1], 0.4f, 1e-6);
  EXPECT_NEAR(out[2], 0.4f, 1e-6);
  EXPECT_EQ(lo, out[0]);  // the extremes of what it wrote
  EXPECT_EQ(hi, std::max(out[1], out[2]));
  const float first_lo = lo;
  kernels::centre_surround(centre.data(), surround.data(), +1.0f, out.data(), 3, lo, hi);
  EXPECT_NEAR(out[0], 0.8f, 1e-6);
  EXPECT_NEAR(out[1], 0.8f, 1e-6);
  EXPECT_NEAR(out[2], 0.4f, 1e-6);
  EXPECT_EQ(lo, std::min(first_lo, out[2]));  // folded with the first call's
  EXPECT_EQ(hi, std::max(out[0], out[1]));
}

// A map's extremes folded row by row while its differences are written equal a scan of the map
// (every width below, at and above the vector widths), and rescaling with them is
// minmax_normalise.
TEST(MapKernels, CentreSurroundFoldsTheExtremesOfWhatItWrites) {
  for (int width : {1, 3, 7, 15, 16, 17, 33, 53}) {
    const cv::Mat centre = testing_maps::noise(width, 9, 3),
                  surround = testing_maps::noise(width, 9, 4);
    cv::Mat out(9, width, CV_32F);
    float lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < 9; ++y)
      kernels::centre_surround(centre.ptr<float>(y), surround.ptr<float>(y), -1.0f,
                               out.ptr<float>(y), width, lo, hi);
    double scan_lo = 0, scan_hi = 0;
    cv::minMaxLoc(out, &scan_lo, &scan_hi);
    EXPECT_EQ(lo, static_cast<float>(scan_lo)) << width;
    EXPECT_EQ(hi, static_cast<float>(scan_hi)) << width;
    cv::Mat normalised = out.clone();
    kernels::minmax_normalise(span(normalised));
    kernels::rescale_to_unit(span(out), lo, hi);
    EXPECT_EQ(testing_maps::count_different_bits(out, normalised), 0) << width;
  }
}

struct Channels {
  float intensity, rg, by;
};

Channels itti(std::uint8_t b, std::uint8_t g, std::uint8_t r, float floor) {
  const std::array<std::uint8_t, 3> bgr = {b, g, r};
  Channels c{};
  kernels::itti_channels(bgr.data(), 1, floor, &c.intensity, &c.rg, &c.by);
  return c;
}

TEST(MapKernels, IttiChannelsOnHandComputedPixels) {
  const float floor = 0.1f / 3;
  // Pure red: r=1, I=1/3, normalised r=3: R=3, G=B=Y=0.
  Channels c = itti(0, 0, 255, floor);
  EXPECT_NEAR(c.intensity, 1.0f / 3, 1e-6);
  EXPECT_NEAR(c.rg, 3.0f, 1e-5);
  EXPECT_NEAR(c.by, 0.0f, 1e-6);
  // Pure green: G=3 -> RG=-3; Y = 1.5 - 1.5 - 0 = 0.
  c = itti(0, 255, 0, floor);
  EXPECT_NEAR(c.rg, -3.0f, 1e-5);
  EXPECT_NEAR(c.by, 0.0f, 1e-6);
  // Pure blue: B=3.
  c = itti(255, 0, 0, floor);
  EXPECT_NEAR(c.rg, 0.0f, 1e-6);
  EXPECT_NEAR(c.by, 3.0f, 1e-5);
  // Yellow: r=g=1.5 after normalisation: R=G=0.75, Y=1.5.
  c = itti(0, 255, 255, floor);
  EXPECT_NEAR(c.intensity, 2.0f / 3, 1e-6);
  EXPECT_NEAR(c.rg, 0.0f, 1e-6);
  EXPECT_NEAR(c.by, -1.5f, 1e-5);
  // White: achromatic.
  c = itti(255, 255, 255, floor);
  EXPECT_NEAR(c.intensity, 1.0f, 1e-6);
  EXPECT_NEAR(c.rg, 0.0f, 1e-6);
  EXPECT_NEAR(c.by, 0.0f, 1e-6);
  // (r,g,b) = (0.8,0.4,0.2): I=1.4/3, normalised (12/7, 6/7, 3/7): R=7.5/7, G=0, B=0,
  // Y = 9/7 - 3/7 - 3/7 = 3/7.
  c = itti(51, 102, 204, floor);
  EXPECT_NEAR(c.intensity, 1.4f / 3, 1e-6);
  EXPECT_NEAR(c.rg, 7.5f / 7, 1e-5);
  EXPECT_NEAR(c.by, -3.0f / 7, 1e-5);
}

TEST(MapKernels, IttiChannelsBelowTheColourFloorAreZero) {
  // Dark red: I = 30/255/3 = 0.0392.
  Channels c = itti(0, 0, 30, 0.1f);
  EXPECT_NEAR(c.intensity, 30.0f / 255 / 3, 1e-6);
  EXPECT_EQ(c.rg, 0.0f);
  EXPECT_EQ(c.by, 0.0f);
  c = itti(0, 0, 30, 0.01f);  // above a lower floor it is fully red
  EXPECT_NEAR(c.rg, 3.0f, 1e-5);
  c = itti(0, 0, 0, 0.0f);  // black: I = 0 is not above a zero floor; never NaN
  EXPECT_EQ(c.intensity, 0.0f);
  EXPECT_EQ(c.rg, 0.0f);
  EXPECT_EQ(c.by, 0.0f);
}

TEST(MapKernels, MaxChannelSum) {
  const std::array<std::uint8_t, 9> bgr = {10, 20, 30, 200, 100, 50, 0, 0, 255};
  EXPECT_EQ(kernels::max_channel_sum(bgr.data(), 3), 350);
  EXPECT_EQ(kernels::max_channel_sum(bgr.data(), 1), 60);
}

}  // namespace
}  // namespace trailswarm
