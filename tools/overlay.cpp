#include "tools/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace trailswarm {

void draw_overlay(const cv::Mat& frame, const FrameResult& result, cv::Mat& out) {
  if (result.mask_input.size() != frame.size() || result.region_input.size() != frame.size())
    throw std::invalid_argument(
        "draw_overlay: the result has no masks at the frame's size (output.masks: input)");
  frame.copyTo(out);
  const int thickness = std::max(1, out.rows / 160);
  if (result.trail.present || result.trail.probability > 0) {
    const std::string presence = cv::format("trail %.2f", result.trail.probability);
    const cv::Point at(out.cols / 60, out.rows / 14);
    cv::putText(out, presence, at, cv::FONT_HERSHEY_SIMPLEX, out.rows / 500.0, cv::Scalar::all(0),
                3 * thickness, cv::LINE_AA);
    cv::putText(out, presence, at, cv::FONT_HERSHEY_SIMPLEX, out.rows / 500.0, cv::Scalar::all(255),
                thickness, cv::LINE_AA);
  }
  if (!result.found && result.trail.left.empty()) return;
  // The blob tinted red, within its bounding box only: a frame-size tint allocated and blended
  // on every frame cost `run` more than the detector's output stage.
  const cv::Rect box = cv::boundingRect(result.mask_input);
  if (!box.empty()) {
    cv::Mat part = out(box), tinted(box.size(), out.type(), cv::Scalar(0, 0, 255));
    cv::addWeighted(part, 0.45, tinted, 0.55, 0, tinted);
    tinted.copyTo(part, result.mask_input(box));
  }
  const double radians = result.orientation_deg * std::numbers::pi / 180.0;
  const double half = 0.2 * out.rows;
  const cv::Point2d axis(std::sin(radians) * half, -std::cos(radians) * half);
  const cv::Point2d c = result.centroid_input;
  if (result.found) {
    cv::line(out, c - axis, c + axis, cv::Scalar(255, 255, 0), thickness, cv::LINE_AA);
    cv::circle(out, c, 2 * thickness + 1, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
  }
  // The trail's two edges in yellow (the trail model; a two-track trail's median too), else the
  // region's outline; the heading as a green arrow from the bottom centre.
  if (!result.trail.left.empty()) {
    for (const auto* edge : {&result.trail.left, &result.trail.right, &result.trail.median_left,
                             &result.trail.median_right}) {
      std::vector<cv::Point> points(edge->begin(), edge->end());
      cv::polylines(out, points, false, cv::Scalar(0, 255, 255), 2 * thickness, cv::LINE_AA);
    }
  } else {
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(result.region_input, outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, outline, -1, cv::Scalar(0, 255, 255), thickness, cv::LINE_AA);
  }
  if (result.heading_deg) {
    const double heading = *result.heading_deg * std::numbers::pi / 180.0;
    const cv::Point2d base(0.5 * out.cols, out.rows - 1.0);
    const cv::Point2d tip =
        base + cv::Point2d(std::sin(heading), -std::cos(heading)) * 0.3 * out.rows;
    cv::arrowedLine(out, base, tip, cv::Scalar(0, 220, 0), 2 * thickness, cv::LINE_AA, 0, 0.12);
  }
}

void draw_mosaic(const cv::Mat& overlay, const DebugMaps& maps, cv::Mat& out) {
  struct Panel {
    const char *name, *superscript;
    const cv::Mat& map;
  };
  const Panel panels[] = {{"C", "I", maps.conspicuity_intensity},
                          {"C", "C", maps.conspicuity_colour},
                          {"P", "I", maps.pheromone_intensity},
                          {"P", "C", maps.pheromone_colour},
                          {"F", "", maps.field},
                          {"S", "", maps.saliency},
                          {"B", "", maps.backprojection},
                          {"E", "", maps.trail_evidence}};
  constexpr int kColumns = 2, kRows = 4;
  const int height = std::max(1, overlay.rows / kRows);
  const int width = std::max(1, height * maps.field.cols / std::max(1, maps.field.rows));
  out.create(std::max(overlay.rows, kRows * height), overlay.cols + kColumns * width, CV_8UC3);
  out.setTo(cv::Scalar::all(0));
  overlay.copyTo(out(cv::Rect(0, 0, overlay.cols, overlay.rows)));
  const double font = height / 300.0;
  const int margin = std::max(2, height / 32);
  cv::Mat grey, colour;
  for (int i = 0; i < kColumns * kRows; ++i) {
    const Panel& panel = panels[i];
    if (panel.map.empty()) continue;
    double min = 0, max = 0;
    cv::minMaxLoc(panel.map, &min, &max);
    if (min < 0) {  // a signed map (E): -|max| .. |max| on a diverging scale, 0 in the middle
      const double extent = std::max(-min, max);
      panel.map.convertTo(grey, CV_8U, 127.5 / extent, 127.5);
      cv::applyColorMap(grey, colour, cv::COLORMAP_TWILIGHT_SHIFTED);
    } else {
      panel.map.convertTo(grey, CV_8U, max > 0 ? 255.0 / max : 0.0);
      cv::applyColorMap(grey, colour, cv::COLORMAP_INFERNO);
    }
    cv::Mat cell =
        out(cv::Rect(overlay.cols + i % kColumns * width, i / kColumns * height, width, height));
    cv::resize(colour, cell, cell.size(), 0, 0, cv::INTER_NEAREST);
    // the name, its superscript raised and smaller, then the scale: white on a dark outline
    int baseline = 0;
    const cv::Size name_size =
        cv::getTextSize(panel.name, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    const cv::Point at(margin, margin + name_size.height);
    const std::string scale = "  max " + cv::format("%.2f", max);
    const std::tuple<const char*, cv::Point, double> texts[] = {
        {panel.name, at, font},
        {panel.superscript, at + cv::Point(name_size.width, -name_size.height / 2), 0.6 * font},
        {scale.c_str(), at + cv::Point(name_size.width * 2, 0), 0.6 * font}};
    for (const auto& [text, where, size] : texts) {
      cv::putText(cell, text, where, cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar::all(0), 3,
                  cv::LINE_AA);
      cv::putText(cell, text, where, cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar::all(255), 1,
                  cv::LINE_AA);
    }
  }
}

}  // namespace trailswarm
