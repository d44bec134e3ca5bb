#include "pipeline/ego_mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace trailswarm {
namespace {

// The source pixels [first, end) that overlap pixel i of n covering the same length as count
// source pixels: those under [i count / n, (i + 1) count / n).
std::pair<int, int> footprint(int i, int n, int count) {
  const auto start = static_cast<std::int64_t>(i) * count, stop = start + count;
  return {static_cast<int>(start / n), static_cast<int>((stop + n - 1) / n)};
}

// The vehicle at the given size: any vehicle pixel under a pixel masks it (whatever its value,
// however little of the pixel it covers), and the bottom rows.
cv::Mat mask_at(const cv::Mat& source, float bottom, cv::Size size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  if (!source.empty()) {
    cv::Mat rows(size.height, source.cols, CV_8U);  // each target row: any vehicle in its rows
    for (int y = 0; y < size.height; ++y) {
      const auto [first, end] = footprint(y, size.height, source.rows);
      cv::reduce(source.rowRange(first, end) != 0, rows.row(y), 0, cv::REDUCE_MAX);
    }
    for (int x = 0; x < size.width; ++x) {
      const auto [first, end] = footprint(x, size.width, source.cols);
      cv::reduce(rows.colRange(first, end), mask.col(x), 1, cv::REDUCE_MAX);
    }
  }
  const int rows = static_cast<int>(std::lround(bottom * size.height));
  if (rows > 0) mask.rowRange(size.height - rows, size.height).setTo(255);
  return mask;
}

}  // namespace

EgoMask::EgoMask(const Config& config, cv::Size processing, cv::Size map) {
  const std::string& file = config.frame.ego_mask;
  cv::Mat source;
  if (!file.empty()) {
    auto fail = [&](const std::string& what) {
      throw ConfigError("config key 'frame.ego_mask': '" + file + "' " + what);
    };
    if (!std::filesystem::is_regular_file(file)) fail("does not exist");
    source = cv::imread(file, cv::IMREAD_UNCHANGED);
    if (source.empty()) fail("is not an image OpenCV reads");
    if (source.depth() != CV_8U) fail("is not an 8-bit image (non-zero = vehicle)");
    if (source.channels() > 1) {  // a pixel of any non-zero channel is the vehicle
      std::vector<cv::Mat> planes;
      cv::split(source, planes);
      source = planes[0].clone();
      for (std::size_t i = 1; i < planes.size(); ++i) source |= planes[i];
    }
  }
  processing_ = mask_at(source, config.frame.ego_bottom, processing);
  map_ = mask_at(source, config.frame.ego_bottom, map);
  free_pixels_ = map.area() - cv::countNonZero(map_);
  empty_ = free_pixels_ == map.area() && cv::countNonZero(processing_) == 0;

  bottom_.assign(map.width, map.height - 1);
  for (int x = 0; x < map.width; ++x)
    while (bottom_[x] >= 0 && map_.at<std::uint8_t>(bottom_[x], x)) --bottom_[x];
  if (std::all_of(bottom_.begin(), bottom_.end(), [](int b) { return b < 0; }))
    throw ConfigError(
        "config keys 'frame.ego_mask'/'frame.ego_bottom': the vehicle covers every "
        "column of the frame");

  if (empty_) {
    clearance_ = cv::Mat(map, CV_32F, cv::Scalar(static_cast<float>(map.width + map.height)));
  } else {
    cv::distanceTransform(~map_, clearance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  }
  // Each map row's masked runs.
  for (int y = 0; y < map.height; ++y) {
    const std::uint8_t* row = map_.ptr<std::uint8_t>(y);
    for (int x = 0; x < map.width;) {
      if (!row[x]) {
        ++x;
        continue;
      }
      const int first = x;
      while (x < map.width && row[x]) ++x;
      clear_runs_.push_back({y, first, x});
    }
  }
  // Each column's masked runs and the row each is filled from.
  for (int x = 0; x < processing.width; ++x)
    for (int y = 0; y < processing.height;) {
      if (!processing_.at<std::uint8_t>(y, x)) {
        ++y;
        continue;
      }
      const int first = y;
      while (y < processing.height && processing_.at<std::uint8_t>(y, x)) ++y;
      const int source_row = first > 0 ? first - 1 : y < processing.height ? y : -1;
      if (source_row >= 0) fill_runs_.push_back({x, first, y, source_row});
    }
}

void EgoMask::fill(cv::Mat& processing_frame) const {
  CV_Assert(processing_frame.type() == CV_8UC3 && processing_frame.size() == processing_.size());
  for (const FillRun& run : fill_runs_) {
    const cv::Vec3b colour = processing_frame.at<cv::Vec3b>(run.source, run.x);
    for (int y = run.first; y < run.end; ++y) processing_frame.at<cv::Vec3b>(y, run.x) = colour;
  }
}

void EgoMask::clear(cv::Mat& map) const {
  if (empty_) return;
  CV_Assert((map.type() == CV_32F || map.type() == CV_8U) && map.size() == map_.size());
  for (const ClearRun& run : clear_runs_)
    if (map.type() == CV_32F)
      std::fill(map.ptr<float>(run.y) + run.first, map.ptr<float>(run.y) + run.end, 0.0f);
    else
      std::fill(map.ptr<std::uint8_t>(run.y) + run.first, map.ptr<std::uint8_t>(run.y) + run.end,
                0);
}

}  // namespace trailswarm
