// The stages behind trailswarm::Detector (include/trailswarm/detector.hpp): what crosses frames,
// the per-frame buffers, and process(), the whole frame's data flow (spec section 1) stage by
// stage, in detector.cpp. Internal: not installed; the stream, the tools and the tests reach it
// through DetectorAccess::stages().
#pragma once

#include <array>
#include <chrono>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>
#include <trailswarm/detector.hpp>
#include <trailswarm/types.hpp>

#include "core/aligned.hpp"
#include "core/trace.hpp"
#include "kernels/resample_kernels.hpp"
#include "pipeline/appearance.hpp"
#include "pipeline/blob.hpp"
#include "pipeline/conspicuity.hpp"
#include "pipeline/ego_mask.hpp"
#include "pipeline/field.hpp"
#include "pipeline/motion.hpp"
#include "pipeline/swarm.hpp"
#include "pipeline/trail_model.hpp"

namespace trailswarm {

// Stages A and C and the frame-only part of B for one frame: everything that depends on the
// frame itself (and, for motion, on the frame before it) but not on the detector's field or
// appearance model. A pipelined stream prepares frame t+1 while frame t finishes.
struct PreparedFrame {
  std::chrono::steady_clock::time_point start;  // when prepare() began
  int index = 0;                                // frames prepared before it since reset
  cv::Size input_size;
  cv::Mat processing;         // the input at processing size
  cv::Mat map_bgr, map_bins;  // map-size frame and its histogram bins (stage B)
  cv::Mat trail_cues;         // the trail model's per-pixel cues (TrailCues)
  cv::Mat conspicuity_intensity, conspicuity_colour;
  MotionEstimate motion;
  StageTimes times;  // conspicuity, appearance and motion filled in
};

class Detector::Stages {
 public:
  // Throws ConfigError if the config is invalid.
  explicit Stages(const Config& config);
  // Not copyable: a copy would share the cv::Mat buffers (Detector moves the pointer).
  Stages(const Stages&) = delete;
  Stages& operator=(const Stages&) = delete;

  // Detector::process(), as documented there.
  const FrameResult& process(const cv::Mat& bgr);
  const FrameResult& process(const cv::Mat& bgr, const cv::Mat& external_saliency);

  // The two halves of process(), for pipelining. prepare() checks the frame (throws InputError)
  // and runs stages A, C and the frame-only part of B; it must see the frames in order.
  // finish() runs the rest for a prepared frame; frames must be finished in the order they
  // were prepared. process(f) is exactly prepare(f, p) followed by finish(p).
  void prepare(const cv::Mat& bgr, PreparedFrame& frame);
  // prepare() in parts, so that a stream can run each part of different frames at once:
  // prepare_input() (checks, resizes to processing size) and then the three independent
  // steps in any order, each seeing the frames in order.
  enum class PrepareStep { kConspicuity, kAppearance, kMotion };
  void prepare_input(const cv::Mat& bgr, PreparedFrame& frame);
  void prepare_step(PrepareStep step, PreparedFrame& frame);
  const FrameResult& finish(const PreparedFrame& frame, const cv::Mat* external_saliency = nullptr);

  // Forgets the sequence: field, appearance model, motion history and frame counter.
  void reset();

  // Records one span per stage per frame into trace (nullptr stops); the trace must outlive
  // the detector's use of it.
  void set_trace(Trace* trace) { trace_ = trace; }

  const Config& config() const { return config_; }
  // The maps of the last processed frame (views into the detector's buffers).
  DebugMaps debug_maps() const;
  const AppearanceModel& appearance() const { return appearance_; }
  // The trail model's estimate of the last frame (its presence cues, for calibration).
  const TrailEstimate& trail() const { return trail_.estimate(); }
  // The trail model itself (whether it has learned an appearance), for the tests.
  const TrailModel& trail_model() const { return trail_; }

 private:
  // Both conspicuity maps of the last frame are zero: a frame without any structure.
  bool featureless() const;
  // The weight of the field's normalised input: 0 on a featureless frame, else 1 or (with
  // field.evidence) the evidence mapped from [evidence_floor, evidence_full] to [0, 1].
  float field_input_weight() const;
  // The blob's threshold on a field whose peak is peak (output.threshold_mode).
  float blob_threshold(float peak) const;
  // The input frame at processing size (area when shrinking, bilinear when growing, per axis).
  void to_processing_size(const cv::Mat& bgr, cv::Mat& processing);

  // Stage G's gate: the paper's (a centred blob), with the confidence, the blob's overlap with
  // the previous frame's warped blob and its clearance from the ego vehicle.
  bool learning_gate(const Blob& blob) const;
  // Stage T: the trail's shape, region, heading and presence into r.
  void trail_outputs(const TrailEstimate& trail, cv::Size input, FrameResult& r);
  // The masks output.masks asks for into r: the blob's and the region's, at map size (headers of
  // the stages' own), scaled to the input.
  void publish_masks(cv::Size input, FrameResult& r);

  Config config_;
  cv::Size processing_size_, map_size_;
  EgoMask ego_;
  ConspicuityStage conspicuity_;
  AppearanceModel appearance_;
  MotionEstimator motion_;
  Swarm swarm_;
  NeuralField field_;
  BlobExtractor blobs_;
  TrailCues trail_cues_;
  TrailModel trail_;
  int frame_index_ = 0;  // frames finished since reset
  float evidence_ = 0;   // this frame's trail evidence (trail_evidence; 1 without a colour model)
  SwarmPlan::Band creation_band_{0, 0};  // from the last frame's trail (width 0: the bootstrap)
  int prepared_frames_ = 0;              // frames prepared since reset (trace labels)
  Trace* trace_ = nullptr;

  // per-frame buffers, allocated once (the input resampling again when the input size changes)
  cv::Size resampled_input_size_;
  kernels::Resampling input_to_processing_, processing_to_map_;
  AlignedVector<float> input_scratch_, processing_scratch_;
  PreparedFrame prepared_;  // for process()
  cv::Mat backprojection_;
  std::array<cv::Mat, 2> last_conspicuity_;  // headers of the last finished frame's C^I, C^C
  std::array<cv::Mat, 2> pheromone_;
  cv::Mat warped_field_, saliency_, field_input_, field_activation_, external_;
  cv::Mat trail_core_, background_, margin_scratch_;  // stage G, ratio variant
  cv::Mat blob_mask_,
      region_mask_;  // map size, 255 inside: made on every frame, published if asked
  FrameResult result_;
};

// How trailswarm's own stream, tools and tests reach a detector's stages (Detector's friend; the
// installed header names no more than that).
struct DetectorAccess {
  using Stages = Detector::Stages;
  static Stages& stages(Detector& detector) { return *detector.stages_; }
};

}  // namespace trailswarm
