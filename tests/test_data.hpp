// Where the real test data are: $TRAILSWARM_DATA_DIR, else the CMake option TRAILSWARM_DATA_DIR
// (default ../shared/data beside the checkout). Tests that need them skip when absent.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace trailswarm::testing_data {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("TRAILSWARM_DATA_DIR"); env && *env) return env;
  return TRAILSWARM_DATA_DIR;
}

// YCOR labels (BGR) -> trail mask: smooth trail (178,176,153) or rough trail (156,76,30) in RGB.
inline cv::Mat ycor_trail_mask(const cv::Mat& labels_bgr) {
  cv::Mat smooth, rough;
  cv::inRange(labels_bgr, cv::Scalar(153, 176, 178), cv::Scalar(153, 176, 178), smooth);
  cv::inRange(labels_bgr, cv::Scalar(30, 76, 156), cv::Scalar(30, 76, 156), rough);
  return smooth | rough;
}

}  // namespace trailswarm::testing_data

#define TRAILSWARM_REQUIRE_DATA(subdir)                                              \
  do {                                                                               \
    if (!std::filesystem::exists(::trailswarm::testing_data::data_dir() / (subdir))) \
      GTEST_SKIP() << "real data not found at "                                      \
                   << (::trailswarm::testing_data::data_dir() / (subdir)).string()   \
                   << " (set TRAILSWARM_DATA_DIR)";                                  \
  } while (0)
