// Stage C: the inter-frame homography (spec section 5) on synthetic frames warped by a known
// homography, its failure mode, and its conversion to map coordinates.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/motion.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

constexpr int kW = 640, kH = 480;

cv::Point2d apply(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

// Largest distance between the two homographies' images of a grid of points at least `margin`
// pixels from the border.
double max_grid_error(const cv::Matx33d& estimate, const cv::Matx33d& truth, int margin = 40) {
  double worst = 0;
  for (int y = margin; y <= kH - margin; y += 20)
    for (int x = margin; x <= kW - margin; x += 20) {
      const cv::Point2d d =
          apply(estimate, {double(x), double(y)}) - apply(truth, {double(x), double(y)});
      worst = std::max(worst, std::hypot(d.x, d.y));
    }
  return worst;
}

// The frame that follows `frame` when the scene moves by h (previous -> current).
cv::Mat moved(const cv::Mat& frame, const cv::Matx33d& h) {
  cv::Mat out;
  cv::warpPerspective(frame, out, h, frame.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT101);
  return out;
}

cv::Matx33d translation(double dx, double dy) {
  return {1, 0, dx, 0, 1, dy, 0, 0, 1};
}

cv::Matx33d rotation_about_centre(double degrees, double dx, double dy) {
  const cv::Mat r = cv::getRotationMatrix2D(cv::Point2f(kW / 2.0f, kH / 2.0f), degrees, 1.0);
  cv::Matx33d h = cv::Matx33d::eye();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) h(i, j) = r.at<double>(i, j);
  return translation(dx, dy) * h;
}

MotionEstimate estimate_pair(const cv::Mat& first, const cv::Mat& second) {
  MotionEstimator estimator{Config{}};
  const MotionEstimate start = estimator.estimate(first);
  EXPECT_TRUE(start.ok);
  EXPECT_EQ(start.homography, cv::Matx33d::eye());
  return estimator.estimate(second);
}

TEST(MotionEstimator, RecoversASubpixelTranslation) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 21);
  const cv::Matx33d truth = translation(7.5, -4.2);
  const MotionEstimate m = estimate_pair(frame, moved(frame, truth));
  ASSERT_TRUE(m.ok);
  EXPECT_GE(m.inliers, Config{}.motion.min_inliers);
  EXPECT_LT(max_grid_error(m.homography, truth), 0.5) << cv::Mat(m.homography);
}

TEST(MotionEstimator, RecoversARotationAboutTheCentrePlusAShift) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 22);
  const cv::Matx33d truth = rotation_about_centre(2.0, 5.0, 3.0);
  const MotionEstimate m = estimate_pair(frame, moved(frame, truth));
  ASSERT_TRUE(m.ok);
  EXPECT_LT(max_grid_error(m.homography, truth), 0.5) << cv::Mat(m.homography);
  // Not the identity: the estimate really moved points.
  EXPECT_GT(max_grid_error(m.homography, cv::Matx33d::eye()), 5.0);
}

TEST(MotionEstimator, FirstFrameAfterResetIsTheIdentity) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 23);
  const cv::Mat next = moved(frame, translation(6, 0));
  MotionEstimator estimator{Config{}};
  MotionEstimate m = estimator.estimate(frame);
  EXPECT_TRUE(m.ok);
  EXPECT_EQ(m.homography, cv::Matx33d::eye());
  m = estimator.estimate(next);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.homography(0, 2), 6.0, 0.5);
  estimator.reset();
  m = estimator.estimate(next);
  EXPECT_TRUE(m.ok);
  EXPECT_EQ(m.homography, cv::Matx33d::eye());
  // And the frame after that is measured against `next`, not against `frame`.
  m = estimator.estimate(moved(next, translation(0, 5)));
  ASSERT_TRUE(m.ok);
  EXPECT_LT(max_grid_error(m.homography, translation(0, 5)), 0.5);
}

TEST(MotionEstimator, FeaturelessFramesReportFailureAndTheIdentity) {
  const cv::Mat flat(kH, kW, CV_8UC3, cv::Scalar(90, 120, 150));
  MotionEstimator estimator{Config{}};
  EXPECT_TRUE(estimator.estimate(flat).ok);  // the first frame
  const MotionEstimate m = estimator.estimate(flat);
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.homography, cv::Matx33d::eye());
  EXPECT_EQ(m.inliers, 0);
}

TEST(MotionEstimator, DisabledAlwaysReportsTheIdentity) {
  Config config;
  config.motion.enabled = false;
  MotionEstimator estimator(config);
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 24);
  estimator.estimate(frame);
  const MotionEstimate m = estimator.estimate(moved(frame, translation(9, 9)));
  EXPECT_TRUE(m.ok);
  EXPECT_EQ(m.homography, cv::Matx33d::eye());
}

TEST(ToMapCoordinates, IdentityStaysIdentity) {
  const cv::Matx33d h = to_map_coordinates(cv::Matx33d::eye(), {kW, kH}, {160, 120});
  EXPECT_LT(cv::norm(h - cv::Matx33d::eye(), cv::NORM_INF), 1e-12);
}

TEST(ToMapCoordinates, TranslationIsScaled) {
  const cv::Matx33d h = to_map_coordinates(translation(8, 4), {kW, kH}, {160, 120});
  EXPECT_LT(cv::norm(h - translation(2, 1), cv::NORM_INF), 1e-12) << cv::Mat(h);
}

TEST(ToMapCoordinates, CommutesWithThePixelCentreScaling) {
  // A processing pixel centre p maps to the map pixel centre (p + 0.5) * s - 0.5; moving in
  // processing pixels and then scaling equals scaling and then moving with the map homography.
  const cv::Size map(160, 60);  // a different scale per axis
  const cv::Matx33d hp = rotation_about_centre(3.0, -6.0, 2.5);
  const cv::Matx33d hm = to_map_coordinates(hp, {kW, kH}, map);
  const double sx = 160.0 / kW, sy = 60.0 / kH;
  auto to_map = [&](cv::Point2d p) {
    return cv::Point2d((p.x + 0.5) * sx - 0.5, (p.y + 0.5) * sy - 0.5);
  };
  for (cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(100, 400), cv::Point2d(639, 479),
                        cv::Point2d(320.5, 17.25)}) {
    const cv::Point2d a = to_map(apply(hp, p));
    const cv::Point2d b = apply(hm, to_map(p));
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
  }
}

}  // namespace
}  // namespace trailswarm
