// The paper's Fig. 4 view: the input with the trail blob in red and its orientation; and the
// mosaic that adds, beside it, the maps of Fig. 1.
#pragma once

#include <opencv2/core.hpp>
#include <trailswarm/types.hpp>

namespace trailswarm {

// Draws into out (same size as frame): frame with the blob tinted red, its centroid and a line
// along its principal axis. The result must hold its masks at the frame's size (output.masks:
// input); throws std::invalid_argument otherwise.
void draw_overlay(const cv::Mat& frame, const FrameResult& result, cv::Mat& out);

// Draws into out: overlay on the left and, to its right, the maps in three rows of two, C^I C^C /
// P^I P^C / F S, together as tall as the overlay; each in false colour (inferno) from 0 to its
// own maximum, which its label gives.
void draw_mosaic(const cv::Mat& overlay, const DebugMaps& maps, cv::Mat& out);

}  // namespace trailswarm
