// Stage A: the conspicuity maps C^I (intensity) and C^C (colour), Itti, Koch & Niebur (1998)
// restricted to those two features (spec section 3).
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>

#include "core/aligned.hpp"
#include "kernels/resample_kernels.hpp"

namespace trailswarm {

class ConspicuityStage {
 public:
  explicit ConspicuityStage(const Config& config);

  // bgr: CV_8UC3 at processing size. intensity, colour: CV_32F at map size, in [0,1].
  void compute(const cv::Mat& bgr, cv::Mat& intensity, cv::Mat& colour);

 private:
  static constexpr int kRingRows = 5;  // level-0 rows one level-1 row is filtered from
  // Adds sum over (c,s) of N(|centre(c) + sign * surround(s)|) to out (map size).
  void centre_surround_sum(const std::vector<cv::Mat>& pyramid, float sign, cv::Mat& out);

  ConspicuityConfig params_;
  cv::Size processing_size_, map_size_;
  int levels_;                                                // pyramid levels 0..levels_-1
  std::vector<cv::Mat> intensity_, red_green_, blue_yellow_;  // Gaussian pyramids (level 0 may
                                                              // be a ring of kRingRows rows)
  std::vector<cv::Mat> upsampled_, difference_;               // per centre level scratch
  // Surround level s to centre level c, per (c, delta) in loop order; centre level c to map size.
  std::vector<kernels::Resampling> surround_to_centre_, centre_to_map_;
  cv::Mat at_map_size_;
  AlignedVector<float> scratch_;  // for pyr_down and resample
  // The frame row each stored level-0 row holds: one per frame row, or the ring's five.
  std::vector<int> level0_source_row_;
};

}  // namespace trailswarm
