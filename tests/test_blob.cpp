// Stage F: the biggest 8-connected component above the threshold, its moments and orientation.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <utility>

#include <opencv2/core.hpp>

#include "pipeline/blob.hpp"

namespace trailswarm {
namespace {

constexpr int kW = 40, kH = 30;

cv::Mat field_with(std::initializer_list<std::pair<int, int>> pixels, float value = 0.9f) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  for (auto [x, y] : pixels) f.at<float>(y, x) = value;
  return f;
}

TEST(BlobExtractor, DiagonalNeighboursAreConnected) {
  // A: 4 pixels touching only diagonally; B: a 3-pixel horizontal run. With 4-connectivity A
  // would be four 1-pixel components and B would win.
  const cv::Mat f = field_with({{2, 2}, {3, 3}, {4, 4}, {5, 5}, {20, 10}, {21, 10}, {22, 10}});
  BlobExtractor extractor(kW, kH);
  cv::Mat mask;
  const Blob blob = extractor.extract(f, 0.85f, mask);
  ASSERT_TRUE(blob.found);
  EXPECT_EQ(blob.area, 4);
  EXPECT_DOUBLE_EQ(blob.cx, 3.5);
  EXPECT_DOUBLE_EQ(blob.cy, 3.5);
  ASSERT_EQ(mask.type(), CV_8U);
  ASSERT_EQ(mask.size(), f.size());
  EXPECT_EQ(cv::countNonZero(mask), 4);
  for (int i = 2; i <= 5; ++i) EXPECT_EQ(mask.at<std::uint8_t>(i, i), 255);
  EXPECT_EQ(mask.at<std::uint8_t>(10, 21), 0);
}

TEST(BlobExtractor, PicksTheBiggestComponent) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  f(cv::Rect(1, 1, 3, 3)).setTo(0.95f);   // 9 px, first in raster order
  f(cv::Rect(20, 15, 5, 4)).setTo(0.9f);  // 20 px
  f(cv::Rect(30, 2, 2, 2)).setTo(1.0f);   // 4 px, highest values
  BlobExtractor extractor(kW, kH);
  cv::Mat mask;
  const Blob blob = extractor.extract(f, 0.85f, mask);
  ASSERT_TRUE(blob.found);
  EXPECT_EQ(blob.area, 20);
  EXPECT_DOUBLE_EQ(blob.cx, 22.0);
  EXPECT_DOUBLE_EQ(blob.cy, 16.5);
  EXPECT_EQ(cv::countNonZero(mask), 20);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(20, 15, 5, 4))), 20);
}

TEST(BlobExtractor, TiesGoToTheFirstComponentInRasterOrder) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  f(cv::Rect(30, 3, 2, 2)).setTo(0.9f);  // starts on row 3
  f(cv::Rect(5, 10, 2, 2)).setTo(0.9f);  // starts on row 10
  BlobExtractor extractor(kW, kH);
  cv::Mat mask;
  const Blob blob = extractor.extract(f, 0.85f, mask);
  ASSERT_TRUE(blob.found);
  EXPECT_DOUBLE_EQ(blob.cx, 30.5);
  EXPECT_DOUBLE_EQ(blob.cy, 3.5);
}

TEST(BlobExtractor, ThresholdIsStrict) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  f(cv::Rect(0, 0, 10, 10)).setTo(0.85f);  // exactly at the threshold: not above
  f(cv::Rect(20, 20, 2, 1)).setTo(std::nextafter(0.85f, 1.0f));
  BlobExtractor extractor(kW, kH);
  cv::Mat mask;
  const Blob blob = extractor.extract(f, 0.85f, mask);
  ASSERT_TRUE(blob.found);
  EXPECT_EQ(blob.area, 2);
  EXPECT_DOUBLE_EQ(blob.cx, 20.5);
  EXPECT_DOUBLE_EQ(blob.cy, 20.0);
}

TEST(BlobExtractor, NoComponentGivesNotFoundAndAnEmptyMask) {
  BlobExtractor extractor(kW, kH);
  cv::Mat mask;
  // A first call leaves a blob in the mask; the second must clear it.
  ASSERT_TRUE(extractor.extract(field_with({{3, 3}}), 0.85f, mask).found);
  const cv::Mat f = field_with({{3, 3}, {10, 10}}, 0.5f);
  const Blob blob = extractor.extract(f, 0.85f, mask);
  EXPECT_FALSE(blob.found);
  EXPECT_EQ(blob.area, 0);
  ASSERT_EQ(mask.size(), f.size());
  ASSERT_EQ(mask.type(), CV_8U);
  EXPECT_EQ(cv::countNonZero(mask), 0);
}

TEST(BlobExtractor, CentroidAndSecondMomentsOfAnLShape) {
  // (1,1) (2,1) (3,1) / (1,2) / (1,3)
  const cv::Mat f = field_with({{1, 1}, {2, 1}, {3, 1}, {1, 2}, {1, 3}});
  BlobExtractor extractor(kW, kH);
  cv::Mat mask;
  const Blob blob = extractor.extract(f, 0.85f, mask);
  ASSERT_TRUE(blob.found);
  EXPECT_EQ(blob.area, 5);
  EXPECT_NEAR(blob.cx, 1.6, 1e-12);     // (1+2+3+1+1)/5
  EXPECT_NEAR(blob.cy, 1.6, 1e-12);     // (1+1+1+2+3)/5
  EXPECT_NEAR(blob.mu20, 0.64, 1e-12);  // (1+4+9+1+1)/5 - 1.6^2
  EXPECT_NEAR(blob.mu02, 0.64, 1e-12);
  EXPECT_NEAR(blob.mu11, -0.36, 1e-12);  // (1+2+3+2+3)/5 - 1.6^2
}

Blob extract(const cv::Mat& f) {
  BlobExtractor extractor(f.cols, f.rows);
  cv::Mat mask;
  return extractor.extract(f, 0.85f, mask);
}

TEST(BlobOrientation, VerticalBarIsZero) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  f(cv::Rect(10, 3, 3, 20)).setTo(1.0f);
  EXPECT_NEAR(blob_orientation_deg(extract(f), 1, 1), 0.0, 1e-9);
}

TEST(BlobOrientation, HorizontalBarIsNinety) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  f(cv::Rect(5, 10, 25, 3)).setTo(1.0f);
  EXPECT_NEAR(blob_orientation_deg(extract(f), 1, 1), 90.0, 1e-9);
}

cv::Mat diagonal_bar(bool lean_right) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  for (int i = 0; i < 20; ++i) {
    const int y = 25 - i;                       // going up the image
    const int x = lean_right ? 5 + i : 30 - i;  // to the right or to the left
    f.at<float>(y, x) = 1.0f;
    f.at<float>(y, x + 1) = 1.0f;  // two pixels thick
  }
  return f;
}

TEST(BlobOrientation, LeaningRightAtTheTopIsPlus45) {
  EXPECT_NEAR(blob_orientation_deg(extract(diagonal_bar(true)), 1, 1), 45.0, 0.5);
}

TEST(BlobOrientation, LeaningLeftAtTheTopIsMinus45) {
  EXPECT_NEAR(blob_orientation_deg(extract(diagonal_bar(false)), 1, 1), -45.0, 0.5);
}

TEST(BlobOrientation, NonUniformScalingChangesTheAngle) {
  // A one-pixel diagonal (1 right per 1 up) stretched twice as wide: 2 right per 1 up.
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  for (int i = 0; i < 20; ++i) f.at<float>(25 - i, 5 + i) = 1.0f;
  const Blob blob = extract(f);
  EXPECT_NEAR(blob_orientation_deg(blob, 2, 1), std::atan2(2.0, 1.0) * 180 / CV_PI, 1e-6);
  EXPECT_NEAR(blob_orientation_deg(blob, 1, 2), std::atan2(1.0, 2.0) * 180 / CV_PI, 1e-6);
}

// Nearest-neighbour scaling: output (x, y) is source (x * cols / width, y * rows / height),
// rounded down, for growing, shrinking and mixed, even and odd sizes.
TEST(ScaleMaskNearest, TakesTheSourcePixelOfTheDefinition) {
  cv::RNG rng(7);
  for (const auto& [source, target] :
       std::initializer_list<std::pair<cv::Size, cv::Size>>{{{160, 120}, {640, 480}},
                                                            {{160, 120}, {1024, 544}},
                                                            {{7, 5}, {23, 11}},
                                                            {{40, 30}, {17, 9}},
                                                            {{33, 20}, {50, 7}},
                                                            {{16, 16}, {16, 16}},
                                                            {{5, 3}, {1, 1}}}) {
    cv::Mat mask(source, CV_8U);
    rng.fill(mask, cv::RNG::UNIFORM, 0, 256);
    cv::Mat scaled;
    scale_mask_nearest(mask, scaled, target);
    ASSERT_EQ(scaled.size(), target);
    int wrong = 0;
    for (int y = 0; y < target.height; ++y)
      for (int x = 0; x < target.width; ++x)
        wrong += scaled.at<std::uint8_t>(y, x) !=
                 mask.at<std::uint8_t>(y * source.height / target.height,
                                       x * source.width / target.width);
    EXPECT_EQ(wrong, 0) << source << " -> " << target;
  }
}

// The region: the seed plus every pixel above the threshold 8-connected to it.
TEST(BlobExtractor, GrowKeepsTheSeedAndWhatIsConnectedToItAboveTheThreshold) {
  cv::Mat f = cv::Mat::zeros(kH, kW, CV_32F);
  f(cv::Rect(5, 5, 10, 6)).setTo(0.6f);    // around the seed
  f(cv::Rect(15, 11, 3, 3)).setTo(0.6f);   // touches the first diagonally only
  f(cv::Rect(30, 20, 4, 4)).setTo(0.99f);  // above the threshold but apart
  f(cv::Rect(5, 12, 4, 4)).setTo(0.2f);    // connected but below the threshold
  cv::Mat seed = cv::Mat::zeros(kH, kW, CV_8U);
  seed(cv::Rect(7, 7, 2, 2)).setTo(255);
  seed.at<std::uint8_t>(0, 0) = 255;  // a seed pixel below the threshold stays in
  BlobExtractor extractor(kW, kH);
  cv::Mat region;
  const int area = extractor.grow(f, 0.5f, seed, region);
  EXPECT_EQ(area, 60 + 9 + 1);
  EXPECT_EQ(cv::countNonZero(region), area);
  EXPECT_EQ(cv::countNonZero(region(cv::Rect(5, 5, 10, 6))), 60);
  EXPECT_EQ(cv::countNonZero(region(cv::Rect(15, 11, 3, 3))), 9);
  EXPECT_EQ(cv::countNonZero(region(cv::Rect(30, 20, 4, 4))), 0);
  EXPECT_EQ(cv::countNonZero(region(cv::Rect(5, 12, 4, 4))), 0);
  EXPECT_EQ(region.at<std::uint8_t>(0, 0), 255);
  // No seed, no region.
  EXPECT_EQ(extractor.grow(f, 0.5f, cv::Mat::zeros(kH, kW, CV_8U), region), 0);
  EXPECT_EQ(cv::countNonZero(region), 0);
}

cv::Mat band(double top_x, double bottom_x, int rows = kH, int half_width = 2) {
  cv::Mat mask = cv::Mat::zeros(rows, kW, CV_8U);
  for (int y = 0; y < rows; ++y) {
    const int x = cvRound(top_x + (bottom_x - top_x) * y / (rows - 1));
    mask(cv::Rect(x - half_width, y, 2 * half_width + 1, 1)).setTo(255);
  }
  return mask;
}

TEST(TrailHeading, SignAndAngleOfStraightBands) {
  EXPECT_NEAR(*trail_heading_deg(band(20, 20)), 0.0, 1e-9);
  // Far (top) end to the right: leans right, positive; slope 1 pixel per row = 45 degrees.
  EXPECT_NEAR(*trail_heading_deg(band(20 + 14.5, 20 - 14.5)), 45.0, 0.5);
  EXPECT_NEAR(*trail_heading_deg(band(20 - 14.5, 20 + 14.5)), -45.0, 0.5);
  // Scaling mask pixels: twice as wide pixels double the slope.
  EXPECT_NEAR(*trail_heading_deg(band(20 + 7.25, 20 - 7.25), 2, 1),
              std::atan(2 * 14.5 / 29) * 180 / CV_PI, 0.5);
}

// The window is the lower two thirds of the rows (rows 10-29 of 30); at least 5 rows with mask
// pixels there, none short of that.
TEST(TrailHeading, FittedOverTheLowerTwoThirdsWithAtLeastFiveRows) {
  EXPECT_EQ(heading_window_first_row(kH), 10);
  EXPECT_EQ(heading_window_first_row(120), 40);
  EXPECT_FALSE(trail_heading_deg(cv::Mat::zeros(kH, kW, CV_8U)));
  cv::Mat mask = band(20, 20);
  mask.rowRange(0, kH - 5).setTo(0);
  EXPECT_TRUE(trail_heading_deg(mask));  // rows 25-29: 5 rows
  mask.row(kH - 5).setTo(0);
  EXPECT_FALSE(trail_heading_deg(mask));  // 4 rows
  // Rows above the window do not count: a band that bends only there reads straight, and one
  // that lies only there has no heading.
  mask = band(20, 20);
  mask.rowRange(0, 10).setTo(0);
  mask(cv::Rect(0, 0, 5, 10)).setTo(255);
  EXPECT_NEAR(*trail_heading_deg(mask), 0.0, 1e-9);
  mask.rowRange(10, kH).setTo(0);
  EXPECT_FALSE(trail_heading_deg(mask));
}

// A band that curves and widens towards the bottom (a trail seen in perspective): the fit is
// through each row's mean column, whatever the row's width, over the window's rows only.
TEST(TrailHeading, OfACurvingBandOfVaryingWidthIsItsCentrelinesFitOverTheWindow) {
  const int rows = 240, cols = 320;
  auto centre = [&](int y) {
    const double far = (rows - 1.0 - y) / (rows - 1);
    return 100 + 150 * far * far;
  };
  cv::Mat mask = cv::Mat::zeros(rows, cols, CV_8U);
  for (int y = 0; y < rows; ++y) {
    const int half = 3 + 40 * y / rows;  // an odd width, centred on the rounded centre
    const int x = cvRound(centre(y));
    mask(cv::Range(y, y + 1), cv::Range(x - half, x + half + 1)) = 255;
  }
  // The least-squares slope dx/dy of the rounded centreline over rows 80-239.
  double n = 0, sy = 0, sx = 0, syy = 0, sxy = 0;
  for (int y = rows / 3; y < rows; ++y) {
    const double x = cvRound(centre(y));
    n += 1, sy += y, sx += x, syy += 1.0 * y * y, sxy += x * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * syy - sy * sy);
  const double expected = std::atan(-slope) * 180 / CV_PI;
  EXPECT_NEAR(*trail_heading_deg(mask), expected, 1e-9);
  EXPECT_NEAR(expected, 22.7, 0.1);  // (over every row: 32.1 degrees)
}

}  // namespace
}  // namespace trailswarm
