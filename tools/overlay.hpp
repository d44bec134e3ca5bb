// The paper's Fig. 4 view: the input with the trail blob in red and its orientation.
#pragma once

#include <opencv2/core.hpp>

#include "core/types.hpp"

namespace trailswarm {

// Draws into out (same size as frame): frame with the blob tinted red, its centroid and a line
// along its principal axis.
void draw_overlay(const cv::Mat& frame, const FrameResult& result, cv::Mat& out);

}  // namespace trailswarm
