// Stage F: the trail blob, the biggest 8-connected component of F above the threshold
// (paper section 5, spec section 7), with its moments.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace trailswarm {

struct Blob {
  bool found = false;
  int area = 0;                         // pixels
  double cx = -1, cy = -1;              // centroid, map pixels
  double mu20 = 0, mu02 = 0, mu11 = 0;  // central second moments (per pixel)
};

class BlobExtractor {
 public:
  BlobExtractor(int map_width, int map_height);
  // field: CV_32F. Pixels strictly above threshold form components. mask: CV_8U, 255 on the
  // biggest component (ties: the first in raster order).
  Blob extract(const cv::Mat& field, float threshold, cv::Mat& mask);
  // The pixels of field above threshold 8-connected to the seed mask, and the seed itself.
  // region: CV_8U, 255 inside. Returns its area.
  int grow(const cv::Mat& field, float threshold, const cv::Mat& seed, cv::Mat& region);

 private:
  std::vector<int> label_;  // 0 = background or unvisited, k > 0 component id
  std::vector<int> stack_;
};

// Nearest-neighbour rescaling of a CV_8U mask (out pixel x takes source column x * w / W), into
// out's existing buffer when the size matches: no allocation in steady state.
void scale_mask_nearest(const cv::Mat& mask, cv::Mat& out, cv::Size size);

// Principal-axis angle in degrees, (-90, 90]: 0 = straight up the image, positive when the upper
// end leans right. sx, sy scale map pixels to the target frame (non-uniform scaling changes it).
double blob_orientation_deg(const Blob& blob, double sx, double sy);

// The rows a reported heading is fitted over: the lower two thirds of a mask's (from row rows / 3
// down), the near part of the trail a robot steers by. The detector, colour-seg and eval's ground
// truth all fit there.
constexpr int heading_window_first_row(int rows) {
  return rows / 3;
}

// The trail's heading from a mask (CV_8U, non-zero on the trail) in degrees, (-90, 90): a
// least-squares line x = a + b y through the mean column of each row of the heading window with
// mask pixels; 0 for a line straight up the image, positive when it leans right going up. sx, sy
// scale mask pixels to the target frame. None with fewer than 5 such rows.
std::optional<double> trail_heading_deg(const cv::Mat& mask, double sx = 1, double sy = 1);

// The curvature of a centreline at its first point, 1 / pixel: a least-squares parabola
// x = a + b y + c y^2 through the points, 2 c / (1 + b^2)^1.5 at the first point's y; positive
// when the line bends right going up the image. 0 with fewer than 3 points or rows.
double centreline_curvature(const std::vector<cv::Point2f>& points);

}  // namespace trailswarm
