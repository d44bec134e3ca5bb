// Stage C: the inter-frame homography (spec section 5) on synthetic frames warped by a known
// homography, its failure mode, and its conversion to map coordinates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/motion.hpp"
#include "tests/allocation_counter.hpp"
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
  EXPECT_LT(max_grid_error(m.homography, truth), 0.2) << cv::Mat(m.homography);
}

TEST(MotionEstimator, RecoversARotationAboutTheCentrePlusAShift) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 22);
  const cv::Matx33d truth = rotation_about_centre(2.0, 5.0, 3.0);
  const MotionEstimate m = estimate_pair(frame, moved(frame, truth));
  ASSERT_TRUE(m.ok);
  EXPECT_LT(max_grid_error(m.homography, truth), 0.3) << cv::Mat(m.homography);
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
  EXPECT_NEAR(m.homography(0, 2), 6.0, 0.1);
  estimator.reset();
  m = estimator.estimate(next);
  EXPECT_TRUE(m.ok);
  EXPECT_EQ(m.homography, cv::Matx33d::eye());
  // And the frame after that is measured against `next`, not against `frame`.
  m = estimator.estimate(moved(next, translation(0, 5)));
  ASSERT_TRUE(m.ok);
  EXPECT_LT(max_grid_error(m.homography, translation(0, 5)), 0.2);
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

TEST(MotionEstimator, RecoversALargeShiftThroughThePyramid) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 25);
  const cv::Matx33d truth = translation(-38.0, 26.5);  // about 10 grey pixels per axis
  const MotionEstimate m = estimate_pair(frame, moved(frame, truth));
  ASSERT_TRUE(m.ok);
  EXPECT_LT(max_grid_error(m.homography, truth), 0.2) << cv::Mat(m.homography);
}

TEST(MotionEstimator, IsDeterministic) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 26);
  const cv::Mat next = moved(frame, rotation_about_centre(-1.5, 3.0, -2.0));
  const MotionEstimate a = estimate_pair(frame, next), b = estimate_pair(frame, next);
  EXPECT_EQ(a.homography, b.homography);
  EXPECT_EQ(a.inliers, b.inliers);
}

TEST(MotionEstimator, EstimateDoesNotAllocateInSteadyState) {
  if (!allocation_counter::kCountsAllocations) GTEST_SKIP() << "the sanitizer owns malloc";
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 27);
  const cv::Mat next = moved(frame, rotation_about_centre(1.0, 4.0, 2.0));
  const cv::Mat flat(kH, kW, CV_8UC3, cv::Scalar(90, 120, 150));
  MotionEstimator estimator{Config{}};
  estimator.estimate(frame);
  estimator.estimate(next);
  int ok = 0;
  EXPECT_EQ(allocation_counter::allocations_in([&] {
              for (const cv::Mat* f : {&frame, &next, &frame, &flat, &next, &frame})
                ok += estimator.estimate(*f).ok;
            }),
            0);
  // The counter sees OpenCV's allocations, for one.
  EXPECT_GT(allocation_counter::allocations_in([] { const cv::Mat probe(8, 8, CV_8U); }), 0);
  EXPECT_EQ(ok, 4);  // the flat frame fails, and so does the frame after it
}

// Grey-frame corners of white squares on black, every corner of a square on a multiple of 4
// processing pixels so that the quarter-scale grey image has them on whole pixels, and all of
// them far enough from the edge for a Lucas-Kanade window.
struct Squares {
  cv::Mat bgr = cv::Mat(kH, kW, CV_8UC3, cv::Scalar::all(0));
  std::vector<cv::Point2f> corners;  // grey pixels: the pixel just inside each corner
  Squares() {
    for (int gy = 12; gy + 20 < kH / 4; gy += 30)
      for (int gx = 12; gx + 20 < kW / 4; gx += 30) {
        cv::rectangle(bgr, cv::Rect(4 * gx, 4 * gy, 40, 40), cv::Scalar::all(255), cv::FILLED);
        for (int dy : {0, 9})
          for (int dx : {0, 9}) corners.emplace_back(float(gx + dx), float(gy + dy));
      }
  }
};

double nearest(cv::Point2f p, const std::vector<cv::Point2f>& points) {
  double best = 1e9;
  for (cv::Point2f q : points) best = std::min(best, cv::norm(p - q));
  return best;
}

TEST(MotionCorners, FindsTheCornersOfSquaresAndKeepsTheirDistance) {
  const Squares squares;
  Config config;
  config.motion.max_corners = 200;
  MotionEstimator estimator(config);
  MotionEstimator::Pyramid pyramid = MotionEstimator::make_pyramid(estimator.grey_size());
  estimator.build_pyramid(squares.bgr, pyramid);
  std::vector<cv::Point2f> corners(200);
  const int n = estimator.detect_corners(pyramid, corners);
  corners.resize(n);
  // Every square corner is found (squares are 10 grey pixels wide, the minimum distance 8) ...
  ASSERT_EQ(n, static_cast<int>(squares.corners.size()));
  for (cv::Point2f c : squares.corners) EXPECT_LE(nearest(c, corners), 1.0) << c;
  // ... nothing else is, and no two corners are closer than the minimum distance.
  for (int i = 0; i < n; ++i) {
    EXPECT_LE(nearest(corners[i], squares.corners), 1.0) << corners[i];
    for (int j = 0; j < i; ++j)
      EXPECT_GE(cv::norm(corners[i] - corners[j]), config.motion.corner_min_distance);
  }
}

TEST(MotionCorners, KeepsTheStrongestUpToMaxCornersDeterministically) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 28);
  Config config;
  config.motion.max_corners = 12;
  MotionEstimator estimator(config);
  MotionEstimator::Pyramid pyramid = MotionEstimator::make_pyramid(estimator.grey_size());
  estimator.build_pyramid(frame, pyramid);
  std::vector<cv::Point2f> few(100), again(100);
  EXPECT_EQ(estimator.detect_corners(pyramid, few), 12);
  EXPECT_EQ(estimator.detect_corners(pyramid, again), 12);
  EXPECT_TRUE(std::equal(few.begin(), few.begin() + 12, again.begin()));
  // The 12 best are the first 12 of a longer list.
  MotionEstimator more{Config{}};
  std::vector<cv::Point2f> many(100);
  EXPECT_EQ(more.detect_corners(pyramid, many), 100);
  EXPECT_TRUE(std::equal(few.begin(), few.begin() + 12, many.begin()));
}

TEST(MotionCorners, FlatFrameHasNone) {
  MotionEstimator estimator{Config{}};
  MotionEstimator::Pyramid pyramid = MotionEstimator::make_pyramid(estimator.grey_size());
  estimator.build_pyramid(cv::Mat(kH, kW, CV_8UC3, cv::Scalar(10, 200, 30)), pyramid);
  std::vector<cv::Point2f> corners(100);
  EXPECT_EQ(estimator.detect_corners(pyramid, corners), 0);
}

// Lucas-Kanade alone: corners of one frame tracked into a shifted copy (grey pixels).
void expect_tracks_shift(cv::Point2d shift) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 29);
  // In processing pixels, pixel centres aligned: a grey shift s is a processing shift 4 s.
  const cv::Mat next = moved(frame, translation(4 * shift.x, 4 * shift.y));
  MotionEstimator estimator{Config{}};
  MotionEstimator::Pyramid a = MotionEstimator::make_pyramid(estimator.grey_size()), b = a;
  estimator.build_pyramid(frame, a);
  estimator.build_pyramid(next, b);
  std::vector<cv::Point2f> corners(100), tracked(100);
  std::vector<std::uint8_t> found(100);
  const int n = estimator.detect_corners(a, corners);
  ASSERT_EQ(n, 100);
  estimator.track(a, b, corners, n, tracked, found);
  int good = 0, inside = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Point2d expected = cv::Point2d(corners[i]) + shift;
    // Windows that reach the frame's edge see different borders (the warp reflects, the
    // tracker replicates): those corners may be lost.
    const auto interior = [](cv::Point2d p) {
      constexpr int m = MotionEstimator::kWindowRadius + 1;
      return p.x >= m && p.y >= m && p.x <= kW / 4 - 1 - m && p.y <= kH / 4 - 1 - m;
    };
    if (!interior(corners[i]) || !interior(expected)) continue;
    ++inside;
    good += found[i] && cv::norm(cv::Point2d(tracked[i]) - expected) < 0.1;
  }
  // A few may lock onto a similar patch nearby: RANSAC is there for those.
  EXPECT_GE(good, inside * 95 / 100) << good << " of " << inside << " tracked within 0.1 px";
}

TEST(MotionTracking, FollowsASubpixelShift) {
  expect_tracks_shift({1.3, -0.6});
}

TEST(MotionTracking, FollowsAShiftOfTenPixels) {
  expect_tracks_shift({-9.75, 7.25});
}

TEST(MotionTracking, LosesCornersOnAFlatFrame) {
  const cv::Mat frame = testing_maps::textured_bgr(kW, kH, 30);
  MotionEstimator estimator{Config{}};
  MotionEstimator::Pyramid a = MotionEstimator::make_pyramid(estimator.grey_size()), b = a;
  estimator.build_pyramid(frame, a);
  estimator.build_pyramid(cv::Mat(kH, kW, CV_8UC3, cv::Scalar::all(128)), b);
  std::vector<cv::Point2f> corners(100), tracked(100);
  std::vector<std::uint8_t> found(100);
  const int n = estimator.detect_corners(a, corners);
  estimator.track(a, b, corners, n, tracked, found);
  // Flat target: the error is a constant, the step pushes the window somewhere arbitrary; the
  // result must at least not claim the untouched positions.
  int kept = 0;
  for (int i = 0; i < n; ++i) kept += found[i] && cv::norm(tracked[i] - corners[i]) < 0.1;
  EXPECT_LT(kept, n / 4);
}

// RANSAC alone: 80 exact pairs of a known homography and 20 gross outliers.
TEST(MotionRansac, RecoversTheHomographyAndFlagsTheOutliers) {
  const cv::Matx33d truth(1.02, 0.03, 2.5, -0.025, 0.99, -1.5, 1e-4, -5e-5, 1);
  std::vector<cv::Point2f> from, to;
  cv::RNG rng(31);
  for (int i = 0; i < 100; ++i) {
    // y before x: the order GCC on x86-64 evaluated them in as arguments (testing_maps).
    const double y = rng.uniform(5.0, 115.0), x = rng.uniform(5.0, 155.0);
    const cv::Point2d p(x, y);
    cv::Point2d q = apply(truth, p);
    if (i % 5 == 0) {
      const double dy = rng.uniform(-30.0, -6.0), dx = rng.uniform(6.0, 30.0);
      q += cv::Point2d(dx, dy);
    }
    from.emplace_back(p);
    to.emplace_back(q);
  }
  MotionEstimator estimator{Config{}};
  cv::Matx33d h;
  std::vector<std::uint8_t> inlier(100);
  EXPECT_EQ(estimator.fit_homography(from, to, 100, 0.75, 7, h, inlier), 80);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(inlier[i], i % 5 != 0) << i;
  for (int i = 0; i < 100; ++i) {
    const cv::Point2d e = apply(h, from[i]) - apply(truth, from[i]);
    EXPECT_LT(std::hypot(e.x, e.y), 1e-3);
  }
  // Same stream, same answer.
  cv::Matx33d again;
  estimator.fit_homography(from, to, 100, 0.75, 7, again, inlier);
  EXPECT_EQ(h, again);
}

TEST(MotionRansac, TooFewPairsFindNothing) {
  MotionEstimator estimator{Config{}};
  const std::vector<cv::Point2f> three{{0, 0}, {10, 0}, {0, 10}};
  cv::Matx33d h;
  std::vector<std::uint8_t> inlier(3);
  EXPECT_EQ(estimator.fit_homography(three, three, 3, 0.75, 0, h, inlier), 0);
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
