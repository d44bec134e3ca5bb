// The ego vehicle in view (hood, bumper), excluded from every stage (frame.ego_mask,
// frame.ego_bottom): conspicuity sees the masked pixels filled from above, so the vehicle's edge
// is not conspicuous; p-ants start at the mask's top edge in each column (the paper's "bottom of
// the image", generalised); the back-projection, the field's input and the field itself are zero
// there, so neither the blob nor the region nor learning can reach the vehicle.
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>

namespace trailswarm {

class EgoMask {
 public:
  // Reads frame.ego_mask (an 8-bit image of any size and channel count, non-zero on the vehicle)
  // and adds frame.ego_bottom's rows. Throws ConfigError naming the key and the file when the
  // image cannot be read, is not 8-bit, or leaves no map column free at the top.
  EgoMask(const Config& config, cv::Size processing, cv::Size map);

  bool empty() const { return empty_; }
  const cv::Mat& processing() const { return processing_; }  // CV_8U, 255 on the vehicle
  const cv::Mat& map() const { return map_; }                // CV_8U, 255 on the vehicle
  int free_pixels() const { return free_pixels_; }           // map pixels off the vehicle
  // Per map column, the lowest row above the vehicle (h - 1 without one; -1: a masked column).
  const std::vector<int>& bottom() const { return bottom_; }
  // Per map pixel, the distance to the nearest vehicle pixel (large without a vehicle).
  const cv::Mat& clearance() const { return clearance_; }

  // Replaces each vehicle pixel of the processing frame (CV_8UC3) by the nearest free pixel
  // above it in its column (below it when there is none above).
  void fill(cv::Mat& processing_frame) const;
  // Sets the map's vehicle pixels to 0 (CV_32F or CV_8U, map size). Allocates nothing.
  void clear(cv::Mat& map) const;

 private:
  bool empty_ = true;
  int free_pixels_ = 0;
  cv::Mat processing_, map_, clearance_;
  std::vector<int> bottom_;
  // fill(): each column's runs of vehicle rows [first, end) and the row they are filled from.
  struct FillRun {
    int x, first, end, source;
  };
  std::vector<FillRun> fill_runs_;
  // clear(): each map row's runs of vehicle columns [first, end).
  struct ClearRun {
    int y, first, end;
  };
  std::vector<ClearRun> clear_runs_;
};

}  // namespace trailswarm
