// Stages B and G: the Hue x Saturation reference histogram, its back-projection and the
// learning gate (spec section 6).
#include <gtest/gtest.h>

#include <array>
#include <numeric>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kernels/map_kernels.hpp"
#include "kernels/simd.hpp"
#include "pipeline/appearance.hpp"
#include "pipeline/blob.hpp"

namespace trailswarm {
namespace {

constexpr int kSatBins = AppearanceModel::kSaturationBins;

int bin_of(cv::Vec3b bgr) {
  const cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  cv::Mat bins;
  AppearanceModel::bin_indices(pixel, bins);
  EXPECT_EQ(bins.type(), CV_8U);
  return bins.at<std::uint8_t>(0, 0);
}

TEST(AppearanceBins, HandMadePixels) {
  // bin = hue_bin * 8 + saturation_bin; 8-bit HSV: H in [0,180), S in [0,255].
  EXPECT_EQ(bin_of({0, 0, 255}), 0 * kSatBins + 7);      // red: H 0, S 255
  EXPECT_EQ(bin_of({0, 255, 0}), 4 * kSatBins + 7);      // green: H 60 -> 60*12/180 = 4
  EXPECT_EQ(bin_of({255, 0, 0}), 8 * kSatBins + 7);      // blue: H 120 -> 8
  EXPECT_EQ(bin_of({0, 255, 255}), 2 * kSatBins + 7);    // yellow: H 30 -> 2
  EXPECT_EQ(bin_of({255, 0, 255}), 10 * kSatBins + 7);   // magenta: H 150 -> 10
  EXPECT_EQ(bin_of({128, 128, 255}), 0 * kSatBins + 3);  // pale red: S 127 -> 127*8/256 = 3
  EXPECT_EQ(bin_of({128, 128, 128}), 0);                 // grey: S 0
  EXPECT_EQ(bin_of({255, 255, 255}), 0);                 // white
  EXPECT_EQ(bin_of({0, 0, 0}), 0);                       // black
}

TEST(AppearanceBins, EveryPixelGetsAValidBin) {
  cv::Mat image(64, 64, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::Mat bins;
  AppearanceModel::bin_indices(image, bins);
  ASSERT_EQ(bins.size(), image.size());
  double lo, hi;
  cv::minMaxLoc(bins, &lo, &hi);
  EXPECT_GE(lo, 0);
  EXPECT_LT(hi, AppearanceModel::kBins);
}

// bin_indices reproduces cv::cvtColor(COLOR_BGR2HSV) exactly, for every 8-bit colour, on every
// SIMD target (its row kernel gathers OpenCV's reciprocal tables).
TEST(AppearanceBins, EqualOpenCvHsvForEveryColourOnEveryTarget) {
  cv::Mat image(4096, 4096, CV_8UC3);
  for (int i = 0; i < 1 << 24; ++i)
    image.at<cv::Vec3b>(i >> 12, i & 4095) = {static_cast<std::uint8_t>(i & 255),
                                              static_cast<std::uint8_t>(i >> 8 & 255),
                                              static_cast<std::uint8_t>(i >> 16)};
  cv::Mat hsv;
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
  cv::Mat expected(image.size(), CV_8U);
  int different_pixel_bins = 0;  // kernels::hsv_bin, one pixel at a time
  for (int i = 0; i < 1 << 24; ++i) {
    const cv::Vec3b p = hsv.at<cv::Vec3b>(i >> 12, i & 4095);
    const int hue = std::min(AppearanceModel::kHueBins - 1, p[0] * AppearanceModel::kHueBins / 180);
    const int bin = hue * kSatBins + p[1] * kSatBins / 256;
    expected.at<std::uint8_t>(i >> 12, i & 4095) = static_cast<std::uint8_t>(bin);
    const std::uint8_t* pixel = image.ptr<std::uint8_t>(i >> 12) + 3 * (i & 4095);
    different_pixel_bins += kernels::hsv_bin(pixel, AppearanceModel::kHueBins, kSatBins) != bin;
  }
  EXPECT_EQ(different_pixel_bins, 0);
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    cv::Mat bins;
    AppearanceModel::bin_indices(image, bins);
    EXPECT_EQ(cv::countNonZero(bins != expected), 0) << target.name;
  }
  simd::force_target(0);
}

const cv::Scalar kRed(0, 0, 255), kBlue(255, 0, 0), kGreen(0, 255, 0);

// A 64x48 processing frame: left half red, right half blue. The map is 16x12 (factor 4).
cv::Mat two_colour_frame(cv::Scalar left, cv::Scalar right) {
  cv::Mat frame(48, 64, CV_8UC3, right);
  frame(cv::Rect(0, 0, 32, 48)).setTo(left);
  return frame;
}

cv::Mat map_mask(cv::Rect r) {
  cv::Mat mask = cv::Mat::zeros(12, 16, CV_8U);
  mask(r).setTo(255);
  return mask;
}

float sum(const AppearanceModel::Histogram& h) {
  return std::accumulate(h.begin(), h.end(), 0.0f);
}

TEST(AppearanceModel, EmptyModelBackprojectsZeros) {
  AppearanceModel model{Config{}};
  EXPECT_TRUE(model.empty());
  cv::Mat out;
  model.backproject(two_colour_frame(kRed, kBlue), out);
  ASSERT_EQ(out.type(), CV_32F);
  ASSERT_EQ(out.size(), cv::Size(64, 48));
  EXPECT_EQ(cv::countNonZero(out), 0);
}

TEST(AppearanceModel, LearnedColourBackprojectsToOneOthersToZero) {
  AppearanceModel model{Config{}};
  // Mask on map columns 1..5 -> processing columns 4..23, all red.
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(1, 2, 5, 8)), 1.0f);
  EXPECT_FALSE(model.empty());
  cv::Mat probe(12, 16, CV_8UC3, kBlue);
  probe(cv::Rect(0, 0, 4, 12)).setTo(kRed);
  probe(cv::Rect(12, 0, 4, 12)).setTo(kGreen);
  cv::Mat out;
  model.backproject(probe, out);
  ASSERT_EQ(out.size(), probe.size());
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 16; ++x) {
      const float expected = x < 4 ? 1.0f : 0.0f;
      EXPECT_EQ(out.at<float>(y, x), expected) << "x " << x << " y " << y;
    }
  }
}

TEST(AppearanceModel, MaskIsScaledUpToTheProcessingFrame) {
  // The mask covers map columns 6..9 -> processing columns 24..39: half red, half blue.
  AppearanceModel model{Config{}};
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(6, 0, 4, 12)), 1.0f);
  const auto& h = model.reference();
  // Tolerances are relative 1e-4: the update computes Theta as 1 - (1 - Theta) in float.
  EXPECT_NEAR(h[7], 0.5 * 0.001, 0.5e-7);                 // red
  EXPECT_NEAR(h[8 * kSatBins + 7], 0.5 * 0.001, 0.5e-7);  // blue
  EXPECT_NEAR(sum(h), 0.001, 1e-7);
}

// learn() bins only the pixels under the blob; the histogram must be that of the mask scaled
// up with scale_mask_nearest, also when the frame is not a whole multiple of the map.
TEST(AppearanceModel, HistogramIsThatOfTheNearestScaledMask) {
  cv::Mat frame(67, 101, CV_8UC3), mask(12, 16, CV_8U);
  cv::RNG rng(5);
  rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
  rng.fill(mask, cv::RNG::UNIFORM, 0, 2);
  mask *= 255;
  AppearanceModel model{Config{}};
  const float max_field = 0.7f;
  model.learn(frame, mask, max_field);

  cv::Mat bins, mask_up;
  AppearanceModel::bin_indices(frame, bins);
  scale_mask_nearest(mask, mask_up, frame.size());
  std::array<int, AppearanceModel::kBins> counts{};
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x)
      if (mask_up.at<std::uint8_t>(y, x)) ++counts[bins.at<std::uint8_t>(y, x)];
  const int total = cv::countNonZero(mask_up);
  ASSERT_GT(total, 0);
  const float theta = Config{}.appearance.kappa * max_field;  // h_ref = Theta h from zero
  for (int i = 0; i < AppearanceModel::kBins; ++i)
    EXPECT_EQ(model.reference()[i],
              (1 - (1 - theta)) * static_cast<float>(static_cast<double>(counts[i]) / total))
        << "bin " << i;
}

TEST(AppearanceModel, EmptyMaskLeavesTheModelUntouched) {
  AppearanceModel model{Config{}};
  model.learn(two_colour_frame(kRed, kBlue), cv::Mat::zeros(12, 16, CV_8U), 1.0f);
  EXPECT_TRUE(model.empty());
  EXPECT_EQ(sum(model.reference()), 0.0f);
}

TEST(AppearanceModel, TextUpdateFromZeroSumsToTheta) {
  Config config;  // kappa 0.001, text update
  AppearanceModel model(config);
  const float max_field = 0.9f;
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(0, 0, 8, 12)), max_field);
  const float theta = config.appearance.kappa * max_field;
  EXPECT_NEAR(sum(model.reference()), theta, 1e-4 * theta);
  EXPECT_NEAR(model.reference()[7], theta, 1e-4 * theta);
}

TEST(AppearanceModel, TextUpdateIsAMovingAverage) {
  // h_ref <- (1 - Theta) h_ref + Theta h with Theta = 0.5 * 0.8 = 0.4:
  // after red then blue, h_ref = 0.6 * 0.4 red + 0.4 blue = 0.24 red + 0.4 blue.
  Config config;
  config.appearance.kappa = 0.5f;
  AppearanceModel model(config);
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(0, 0, 8, 12)), 0.8f);
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(8, 0, 8, 12)), 0.8f);
  EXPECT_NEAR(model.reference()[7], 0.24f, 1e-6);
  EXPECT_NEAR(model.reference()[8 * kSatBins + 7], 0.4f, 1e-6);
  EXPECT_NEAR(sum(model.reference()), 0.64f, 1e-6);
  cv::Mat out;
  model.backproject(two_colour_frame(kRed, kBlue)(cv::Rect(0, 0, 64, 12)).clone(), out);
  EXPECT_NEAR(out.at<float>(0, 0), 0.6f, 1e-6);  // red: 0.24 / 0.4
  EXPECT_FLOAT_EQ(out.at<float>(0, 63), 1.0f);   // blue: the largest bin
}

TEST(AppearanceModel, PrintedUpdateWeightsTheOldModelByTheta) {
  // h_ref <- Theta h_ref + (1 - Theta) h, Theta = 0.4: first red -> 0.6 red (sums to 1-Theta);
  // then blue -> 0.4 * 0.6 red + 0.6 blue = 0.24 red + 0.6 blue.
  Config config;
  config.appearance.kappa = 0.5f;
  config.appearance.update = ReferenceUpdate::kPrinted;
  AppearanceModel model(config);
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(0, 0, 8, 12)), 0.8f);
  EXPECT_NEAR(sum(model.reference()), 0.6f, 1e-6);
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(8, 0, 8, 12)), 0.8f);
  EXPECT_NEAR(model.reference()[7], 0.24f, 1e-6);
  EXPECT_NEAR(model.reference()[8 * kSatBins + 7], 0.6f, 1e-6);
  cv::Mat out;
  model.backproject(two_colour_frame(kRed, kBlue)(cv::Rect(0, 0, 64, 12)).clone(), out);
  EXPECT_NEAR(out.at<float>(0, 0), 0.4f, 1e-6);  // 0.24 / 0.6
}

TEST(AppearanceModel, PrintedUpdateWithDefaultKappaSumsToOneMinusTheta) {
  Config config;
  config.appearance.update = ReferenceUpdate::kPrinted;
  AppearanceModel model(config);
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(0, 0, 8, 12)), 1.0f);
  EXPECT_NEAR(sum(model.reference()), 1.0f - 0.001f, 1e-6);
}

TEST(AppearanceModel, ResetEmptiesTheModel) {
  AppearanceModel model{Config{}};
  model.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(0, 0, 8, 12)), 1.0f);
  ASSERT_FALSE(model.empty());
  model.reset();
  EXPECT_TRUE(model.empty());
  EXPECT_EQ(sum(model.reference()), 0.0f);
  cv::Mat out;
  model.backproject(two_colour_frame(kRed, kBlue), out);
  EXPECT_EQ(cv::countNonZero(out), 0);
}

TEST(LearningGate, OpensOnlyNearTheCentreColumnWhenABlobExists) {
  // w = 160: centre column 79.5, gate +-16 px.
  EXPECT_TRUE(learning_gate(true, 79.5, 160, 0.1f));
  EXPECT_TRUE(learning_gate(true, 63.5, 160, 0.1f));
  EXPECT_TRUE(learning_gate(true, 95.5, 160, 0.1f));
  EXPECT_FALSE(learning_gate(true, 63.4, 160, 0.1f));
  EXPECT_FALSE(learning_gate(true, 95.6, 160, 0.1f));
  EXPECT_FALSE(learning_gate(true, 10.0, 160, 0.1f));
  EXPECT_FALSE(learning_gate(false, 79.5, 160, 0.1f));
  // w = 80: centre 39.5, gate +-8 px.
  EXPECT_TRUE(learning_gate(true, 47.0, 80, 0.1f));
  EXPECT_FALSE(learning_gate(true, 48.0, 80, 0.1f));
}

// The ratio variant: B = h_T / (h_T + h_B) from map-pixel bins, learned at the same rate.
TEST(AppearanceModel, RatioBackprojectionIsTheTrailShareOfEachColour) {
  Config config;
  config.appearance.backprojection = Backprojection::kRatio;
  AppearanceModel model(config);
  // Map 16x12: columns 0-7 red, 8-11 blue, 12-15 green. Trail: red and half the blue columns.
  cv::Mat map(12, 16, CV_8UC3, kGreen);
  map(cv::Rect(0, 0, 8, 12)).setTo(kRed);
  map(cv::Rect(8, 0, 4, 12)).setTo(kBlue);
  cv::Mat bins;
  AppearanceModel::bin_indices(map, bins);
  const cv::Mat trail = map_mask(cv::Rect(0, 0, 10, 12));  // 8 red + 2 blue columns
  cv::Mat background;
  cv::bitwise_not(trail, background);  // 2 blue + 4 green columns
  model.learn_ratio(bins, trail, background, 1.0f);
  EXPECT_FALSE(model.empty());
  cv::Mat out;
  model.backproject_bins(bins, out);
  // h_T: red 0.8, blue 0.2; h_B: blue 1/3, green 2/3 (both times Theta).
  const float blue = 0.2f / (0.2f + 1.0f / 3);
  EXPECT_FLOAT_EQ(out.at<float>(0, 0), 1.0f);
  EXPECT_NEAR(out.at<float>(0, 9), blue, 1e-5);
  EXPECT_FLOAT_EQ(out.at<float>(0, 15), 0.0f);
  // The reference variant of the same trail histogram: blue relative to red, the largest bin.
  AppearanceModel reference{Config{}};
  // Map columns 2-11 are processing columns 8-47: 24 red, 16 blue.
  reference.learn(two_colour_frame(kRed, kBlue), map_mask(cv::Rect(2, 0, 10, 12)), 1.0f);
  reference.backproject_bins(bins, out);
  EXPECT_FLOAT_EQ(out.at<float>(0, 0), 1.0f);
  EXPECT_NEAR(out.at<float>(0, 9), 16.0f / 24, 1e-5);
}

TEST(AppearanceModel, RegionMarginsErodeTheCoreAndDilateTheOutside) {
  cv::Mat region = cv::Mat::zeros(20, 30, CV_8U);
  region(cv::Rect(5, 4, 10, 8)).setTo(255);
  cv::Mat core, outside, scratch;
  region_margins(region, 2, core, outside, scratch);
  EXPECT_EQ(cv::countNonZero(core), 6 * 4);
  EXPECT_EQ(cv::countNonZero(core(cv::Rect(7, 6, 6, 4))), 24);
  EXPECT_EQ(cv::countNonZero(outside), 30 * 20 - 14 * 12);
  EXPECT_EQ(cv::countNonZero(outside(cv::Rect(3, 2, 14, 12))), 0);
  region_margins(region, 0, core, outside, scratch);
  EXPECT_EQ(cv::countNonZero(core), 80);
  EXPECT_EQ(cv::countNonZero(outside), 600 - 80);
}

// The trail evidence on known maps: the saliency-weighted mean of B against B's frame mean.
TEST(TrailEvidence, KnownMaps) {
  const cv::Size map(160, 96);
  cv::Mat b(map, CV_32F);
  cv::randu(b, 0.0f, 0.9f);
  b(cv::Rect(60, 40, 20, 30)).setTo(1.0f);  // the most trail-coloured pixels
  cv::Mat s = cv::Mat::zeros(map, CV_32F);
  s(cv::Rect(62, 45, 10, 20)).setTo(0.7f);
  // S only on the highest-B pixels: 1.
  EXPECT_NEAR(trail_evidence(s, b, map.area()), 1.0f, 1e-6);
  // Half of S on them, half on pixels of B = 0: (mean_S B - mean B) / (1 - mean B).
  s(cv::Rect(0, 0, 10, 20)).setTo(0.7f);
  b(cv::Rect(0, 0, 10, 20)).setTo(0.0f);
  const double mean = cv::mean(b)[0];
  EXPECT_NEAR(trail_evidence(s, b, map.area()), (0.5 - mean) / (1 - mean), 1e-5);
  // Uniform B: nothing is more trail-coloured than the frame, 0 (also for B = 1 everywhere).
  EXPECT_EQ(trail_evidence(s, cv::Mat(map, CV_32F, cv::Scalar(0.5f)), map.area()), 0.0f);
  EXPECT_EQ(trail_evidence(s, cv::Mat(map, CV_32F, cv::Scalar(1.0f)), map.area()), 0.0f);
  // No saliency: 0.
  EXPECT_EQ(trail_evidence(cv::Mat::zeros(map, CV_32F), b, map.area()), 0.0f);
  // The same frame above a vehicle (both maps zero there) gives the same evidence.
  cv::Mat b_above = cv::Mat::zeros(120, 160, CV_32F), s_above = b_above.clone();
  b.copyTo(b_above.rowRange(0, 96));
  s.copyTo(s_above.rowRange(0, 96));
  EXPECT_NEAR(trail_evidence(s_above, b_above, map.area()), trail_evidence(s, b, map.area()), 1e-6);
  // B = 0.5 off a vehicle covering 20% of the map: 0, not the 0.17 of a mean over every pixel.
  cv::Mat half = cv::Mat::zeros(120, 160, CV_32F);
  half.rowRange(0, 96).setTo(0.5f);
  EXPECT_EQ(trail_evidence(s_above, half, map.area()), 0.0f);
}

// field.evidence: appearance maps the evidence from [floor, full] to the input weight [0, 1].
TEST(TrailEvidence, WeightRisesLinearlyFromTheFloorToFull) {
  EXPECT_EQ(evidence_weight(0.05f, 0.1f, 0.3f), 0.0f);
  EXPECT_EQ(evidence_weight(0.1f, 0.1f, 0.3f), 0.0f);
  EXPECT_NEAR(evidence_weight(0.15f, 0.1f, 0.3f), 0.25f, 1e-6);
  EXPECT_NEAR(evidence_weight(0.2f, 0.1f, 0.3f), 0.5f, 1e-6);
  EXPECT_EQ(evidence_weight(0.3f, 0.1f, 0.3f), 1.0f);
  EXPECT_EQ(evidence_weight(0.9f, 0.1f, 0.3f), 1.0f);
  EXPECT_EQ(evidence_weight(0.2f, 0.2f, 0.2f), 0.0f);  // a step at floor = full
  EXPECT_EQ(evidence_weight(0.21f, 0.2f, 0.2f), 1.0f);
}

}  // namespace
}  // namespace trailswarm
