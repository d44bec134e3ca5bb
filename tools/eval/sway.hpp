// The sway protocol (spec section 9): a virtual camera rotating about its optical centre over a
// still, so that image and mask move by the same exact homography H = K_out R K_src^-1.
//
// Camera model: the still was taken with focal length f = its width (a 53 degree horizontal field
// of view), principal point at its centre. The virtual camera has the same optical centre and a
// fixed focal length f / s, where s (source pixels per output pixel at the centre) is the largest
// scale for which every view within the sway envelope stays inside the still.
//
// Sway: yaw, pitch and roll are smooth random curves (a sum of three sinusoids with seeded periods
// and phases) that start at 0 (the still's own view). Yaw swings to both sides; at its extremes
// the principal point moves by 1.05 max_shift of the output width (so that pitch and roll never
// bring it under max_shift); pitch reaches +-4% of the output height and roll +-3 degrees.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace trailswarm::eval {

struct SwayOptions {
  int frames = 60;
  cv::Size size{640, 480};  // output frame size
  std::uint64_t seed = 1;
  double max_shift = 0.25;  // yaw extremes, fraction of the output width, both directions
};

struct SwayCamera {
  cv::Matx33d k_source, k_output;
  std::vector<cv::Matx33d> rotations;  // one per frame

  // Maps source pixels to output pixels for frame t.
  cv::Matx33d homography(int t) const { return k_output * rotations[t] * k_source.inv(); }
};

// The camera path for a still of size source; key (e.g. the still's id) and options.seed make
// every still's path different and reproducible. Throws std::invalid_argument for empty sizes.
SwayCamera sway_camera(cv::Size source, const SwayOptions& options, std::uint64_t key);

// Frame t of the sequence: the still and its trail mask (CV_8UC1; empty: none, and trail_out is
// left empty) seen by the camera.
void sway_frame(const SwayCamera& camera, int t, const cv::Mat& image, const cv::Mat& trail,
                cv::Size size, cv::Mat& frame_out, cv::Mat& trail_out);

}  // namespace trailswarm::eval
