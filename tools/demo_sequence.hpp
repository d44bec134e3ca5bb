// Embedded procedural demo sequence: a forward-camera view of a curving natural trail on grass,
// with a trail-coloured distractor patch, a grass band interrupting the trail and hand-held camera
// sway. Every frame comes with its exact ground-truth trail mask.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace trailswarm::demo {

struct DemoOptions {
  int frames = 240;         // sequence length
  cv::Size size{640, 480};  // output frame size
  std::uint32_t seed = 7;   // everything is deterministic from this
};

struct DemoFrame {
  cv::Mat bgr;    // CV_8UC3, options.size
  cv::Mat trail;  // CV_8UC1, options.size, 255 = trail (ground truth), 0 = not trail
};

// Generates the embedded demo sequence. Deterministic: same options -> identical pixels.
// The world is rendered once into a canvas larger than the output; each frame is a homography
// warp of that canvas (a pure camera rotation) plus per-frame sensor noise.
class DemoSequence {
 public:
  explicit DemoSequence(const DemoOptions& options = {});
  int size() const;                  // number of frames
  DemoFrame frame(int index) const;  // 0 <= index < size(); throws std::out_of_range otherwise
  const DemoOptions& options() const;

 private:
  DemoOptions options_;
  cv::Mat canvas_;                  // CV_8UC3 world view, ~1.4x the output size
  cv::Mat canvas_trail_;            // CV_8UC1 ground truth on the canvas
  std::vector<cv::Matx33d> warps_;  // per frame: canvas -> output homography
  std::vector<double> gains_;       // per frame: slow brightness variation
};

}  // namespace trailswarm::demo
