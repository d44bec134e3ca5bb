// The p-ant's receptive fields (spec 4.4) and the creation windows (Eqs. 1-2), on a hand-made
// 10x10 map whose value at (x, y) is 1 + x + 10 y, so every expected number below is worked out
// by hand from the pixel list of the field.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "kernels/map_kernels.hpp"
#include "kernels/receptive_field.hpp"

namespace trailswarm {
namespace {

using kernels::creation_window;
using kernels::field_mean;
using kernels::window_mean;

cv::Mat ramp10() {
  cv::Mat m(10, 10, CV_32F);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) m.at<float>(y, x) = static_cast<float>(1 + x + 10 * y);
  return m;
}

// Actions 0..4 = left, up-left, up, up-right, right.
TEST(FieldMean, InteriorPoint) {
  const cv::Mat m = ramp10();
  const MapView v = view(m);
  // (5,5): left {(4,5),(3,5),(2,5)} = {55,54,53}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 1, 0), 54.0f);
  // up-left {(4,4),(3,3)} = {45,34}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 1, 1), 39.5f);
  // up {(5,4),(5,3)} = {46,36}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 1, 2), 41.0f);
  // up-right {(6,4),(7,3)} = {47,38}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 1, 3), 42.5f);
  // right {(6,5),(7,5),(8,5)} = {57,58,59}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 1, 4), 58.0f);
}

TEST(FieldMean, TopLeftBorderAveragesOnlyInMapPixels) {
  const cv::Mat m = ramp10();
  const MapView v = view(m);
  // (1,1): left {(0,1)} in map, (-1,1), (-2,1) outside -> 11
  EXPECT_FLOAT_EQ(field_mean(v, 1, 1, 1, 0), 11.0f);
  // up-left {(0,0)}, (-1,-1) outside -> 1
  EXPECT_FLOAT_EQ(field_mean(v, 1, 1, 1, 1), 1.0f);
  // up {(1,0)}, (1,-1) outside -> 2
  EXPECT_FLOAT_EQ(field_mean(v, 1, 1, 1, 2), 2.0f);
  // up-right {(2,0)}, (3,-1) outside -> 3
  EXPECT_FLOAT_EQ(field_mean(v, 1, 1, 1, 3), 3.0f);
  // right {(2,1),(3,1),(4,1)} = {13,14,15}
  EXPECT_FLOAT_EQ(field_mean(v, 1, 1, 1, 4), 14.0f);
}

TEST(FieldMean, FieldsEntirelyOutsideReadZero) {
  const cv::Mat m = ramp10();
  const MapView v = view(m);
  // (0,0): nothing to the left or above.
  for (int a = 0; a < 4; ++a) EXPECT_EQ(field_mean(v, 0, 0, 1, a), 0.0f) << "action " << a;
  EXPECT_FLOAT_EQ(field_mean(v, 0, 0, 1, 4), 3.0f);  // {2,3,4}
  // (9,9): bottom-right corner.
  EXPECT_FLOAT_EQ(field_mean(v, 9, 9, 1, 0), 98.0f);  // {99,98,97}
  EXPECT_FLOAT_EQ(field_mean(v, 9, 9, 1, 1), 83.5f);  // {89,78}
  EXPECT_FLOAT_EQ(field_mean(v, 9, 9, 1, 2), 85.0f);  // {90,80}
  EXPECT_EQ(field_mean(v, 9, 9, 1, 3), 0.0f);         // (10,8), (11,7)
  EXPECT_EQ(field_mean(v, 9, 9, 1, 4), 0.0f);         // (10..12, 9)
  // (8,0): right keeps (9,0) only; up is outside.
  EXPECT_FLOAT_EQ(field_mean(v, 8, 0, 1, 4), 10.0f);
  EXPECT_EQ(field_mean(v, 8, 0, 1, 2), 0.0f);
}

TEST(FieldMean, StepScalesTheOffsets) {
  const cv::Mat m = ramp10();
  const MapView v = view(m);
  // step 2 at (5,5): left {(3,5),(1,5)}, (-1,5) outside -> {54,52}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 2, 0), 53.0f);
  // up-left {(3,3),(1,1)} = {34,12}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 2, 1), 23.0f);
  // up {(5,3),(5,1)} = {36,16}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 2, 2), 26.0f);
  // up-right {(7,3),(9,1)} = {38,20}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 2, 3), 29.0f);
  // right {(7,5),(9,5)}, (11,5) outside -> {58,60}
  EXPECT_FLOAT_EQ(field_mean(v, 5, 5, 2, 4), 59.0f);
}

TEST(CreationWindow, ClipsToTheMap) {
  const cv::Mat m = ramp10();
  const MapView v = view(m);
  const auto interior = creation_window(v, 5, 8, 2, 3);
  EXPECT_EQ(interior.x0, 3);
  EXPECT_EQ(interior.x1, 7);
  EXPECT_EQ(interior.y0, 5);
  EXPECT_EQ(interior.y1, 8);

  const auto left_top = creation_window(v, 1, 2, 3, 5);
  EXPECT_EQ(left_top.x0, 0);
  EXPECT_EQ(left_top.x1, 4);
  EXPECT_EQ(left_top.y0, 0);
  EXPECT_EQ(left_top.y1, 2);

  const auto right_bottom = creation_window(v, 9, 9, 3, 2);
  EXPECT_EQ(right_bottom.x0, 6);
  EXPECT_EQ(right_bottom.x1, 9);
  EXPECT_EQ(right_bottom.y0, 7);
  EXPECT_EQ(right_bottom.y1, 9);
}

TEST(CreationWindow, MeanIsOverTheClippedWindow) {
  const cv::Mat m = ramp10();
  const MapView v = view(m);
  // columns 3..7 (mean x 5), rows 6..9 (mean y 7.5): 1 + 5 + 75
  EXPECT_FLOAT_EQ(window_mean(v, creation_window(v, 5, 9, 2, 3)), 81.0f);
  // clipped to columns 0..3 (mean 1.5), rows 0..2 (mean 1): 1 + 1.5 + 10
  EXPECT_FLOAT_EQ(window_mean(v, creation_window(v, 0, 2, 3, 5)), 12.5f);
  // a single pixel
  EXPECT_FLOAT_EQ(window_mean(v, creation_window(v, 4, 6, 0, 0)), 65.0f);
}

// u_k: the max over the window (kernels::rectangle_max).
float window_max(MapView v, kernels::Window w) {
  return kernels::rectangle_max(v, w.x0, w.x1, w.y0, w.y1);
}

TEST(CreationWindow, MaxIncludesTheWindowEdgesOnly) {
  cv::Mat m = cv::Mat::zeros(10, 10, CV_32F);
  const MapView v = view(m);
  const auto w = creation_window(v, 5, 8, 2, 3);  // x 3..7, y 5..8
  EXPECT_EQ(window_max(v, w), 0.0f);
  m.at<float>(5, 7) = 0.7f;   // top-right corner of the window (row 5, column 7)
  m.at<float>(5, 8) = 0.9f;   // just right of it
  m.at<float>(4, 5) = 0.95f;  // just above
  m.at<float>(9, 5) = 0.97f;  // just below
  m.at<float>(8, 2) = 0.99f;  // just left
  EXPECT_FLOAT_EQ(window_max(v, w), 0.7f);
  m.at<float>(8, 3) = 0.8f;  // bottom-left corner
  EXPECT_FLOAT_EQ(window_max(v, w), 0.8f);
}

}  // namespace
}  // namespace trailswarm
