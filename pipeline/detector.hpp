// The trail detector: one object per camera stream. Its process() is the whole frame's data
// flow (spec section 1), stage by stage, in detector.cpp.
//
//   trailswarm::Detector detector(trailswarm::Config{});
//   const trailswarm::FrameResult& r = detector.process(bgr);
//   if (r.found) steer_towards(r.centroid_input, r.orientation_deg);
#pragma once

#include <array>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "core/config.hpp"
#include "core/types.hpp"
#include "pipeline/appearance.hpp"
#include "pipeline/blob.hpp"
#include "pipeline/conspicuity.hpp"
#include "pipeline/field.hpp"
#include "pipeline/motion.hpp"
#include "pipeline/swarm.hpp"

namespace trailswarm {

// Thrown by process() for a frame it cannot take (empty, not 8-bit BGR, more pixels than
// frame.max_input_pixels).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Detector {
 public:
  // Throws ConfigError if the config is invalid.
  explicit Detector(const Config& config);

  // Processes one CV_8UC3 BGR frame of any size; frames of a sequence may differ in size.
  // The result stays valid until the next process() or reset().
  const FrameResult& process(const cv::Mat& bgr);
  // The same frame with an external saliency map in place of stage D (a baseline such as
  // OpenCV's saliency module): any size, single channel, values in [0,1] (CV_32F) or 0-255
  // (CV_8U). Motion compensation, the field, the blob and learning run as usual.
  const FrameResult& process(const cv::Mat& bgr, const cv::Mat& external_saliency);

  // Forgets the sequence: field, appearance model, motion history and frame counter.
  void reset();

  const Config& config() const { return config_; }
  // The maps of the last processed frame (views into the detector's buffers).
  DebugMaps debug_maps() const;
  const AppearanceModel& appearance() const { return appearance_; }

 private:
  const FrameResult& process_frame(const cv::Mat& bgr, const cv::Mat* external_saliency);

  Config config_;
  cv::Size processing_size_, map_size_;
  ConspicuityStage conspicuity_;
  AppearanceModel appearance_;
  MotionEstimator motion_;
  Swarm swarm_;
  NeuralField field_;
  BlobExtractor blobs_;
  int frame_index_ = 0;

  // per-frame buffers, allocated once
  cv::Mat processing_, map_bgr_;
  cv::Mat conspicuity_intensity_, conspicuity_colour_, backprojection_;
  std::array<cv::Mat, 2> pheromone_;
  cv::Mat warped_field_, saliency_, field_activation_, external_;
  FrameResult result_;
};

}  // namespace trailswarm
