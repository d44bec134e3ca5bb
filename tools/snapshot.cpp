#include "tools/snapshot.hpp"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/run_outputs.hpp"

namespace trailswarm {

void write_snapshot(const std::filesystem::path& file, const cv::Mat& view, int width) {
  cv::Mat image = view;
  if (width > 0) {
    cv::resize(view, image, cv::Size(width, std::max(1, view.rows * width / view.cols)), 0, 0,
               cv::INTER_AREA);
    image.convertTo(image, CV_8U, 1.0 / 8);
    image.convertTo(image, CV_8U, 8);
  }
  if (!cv::imwrite(file.string(), image, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw OutputError("cannot write image '" + file.string() + "'");
}

}  // namespace trailswarm
