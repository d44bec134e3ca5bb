#include "tools/overlay.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace trailswarm {

void draw_overlay(const cv::Mat& frame, const FrameResult& result, cv::Mat& out) {
  frame.copyTo(out);
  if (!result.found) return;
  const cv::Scalar red(0, 0, 255);
  cv::Mat tinted(out.size(), out.type(), red);
  cv::addWeighted(out, 0.45, tinted, 0.55, 0, tinted);
  tinted.copyTo(out, result.mask_input);
  const double radians = result.orientation_deg * std::numbers::pi / 180.0;
  const double half = 0.2 * out.rows;
  const cv::Point2d axis(std::sin(radians) * half, -std::cos(radians) * half);
  const cv::Point2d c = result.centroid_input;
  const int thickness = std::max(1, out.rows / 160);
  cv::line(out, c - axis, c + axis, cv::Scalar(255, 255, 0), thickness, cv::LINE_AA);
  cv::circle(out, c, 2 * thickness + 1, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
}

}  // namespace trailswarm
