// The trail detector: one object per camera stream. It holds what crosses frames (the field, the
// trail's colour model, the previous frame) behind a pointer, so the stages can change without
// changing this class's layout.
//
//   trailswarm::Detector detector(trailswarm::Config{});
//   const trailswarm::FrameResult& r = detector.process(bgr);
//   if (r.found) steer_towards(r.centroid_input, r.orientation_deg);
#pragma once

#include <memory>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>
#include <trailswarm/types.hpp>

namespace trailswarm {

// Thrown by process() for a frame it cannot take (empty, not 8-bit BGR, more pixels than
// frame.max_input_pixels).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Detector {
 public:
  // Validates the config (throws ConfigError, also for an ego mask it cannot read) and allocates
  // every buffer.
  explicit Detector(const Config& config);
  ~Detector();
  // Movable, not copyable: a copy would share the buffers its results are views of. A moved-from
  // detector may only be destroyed or assigned to.
  Detector(Detector&& other) noexcept;
  Detector& operator=(Detector&& other) noexcept;
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  // Processes one CV_8UC3 BGR frame of any size; frames of a sequence may differ in size.
  // Throws InputError for a frame it cannot take. The result stays valid until the next
  // process() or reset().
  const FrameResult& process(const cv::Mat& bgr);
  // The same frame with an external saliency map in place of the swarm (a baseline such as
  // OpenCV's saliency module): any size, single channel, values in [0,1] (CV_32F) or 0-255
  // (CV_8U). Motion compensation, the field, the blob and learning run as usual.
  const FrameResult& process(const cv::Mat& bgr, const cv::Mat& external_saliency);

  // Forgets the sequence: field, appearance model, motion history and frame counter.
  void reset();

  const Config& config() const;
  // The maps of the last processed frame (views into the detector's buffers, valid as the result).
  DebugMaps debug_maps() const;

 private:
  class Stages;  // the pipeline, internal to the library
  friend struct DetectorAccess;
  std::unique_ptr<Stages> stages_;
};

}  // namespace trailswarm
