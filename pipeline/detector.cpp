#include "pipeline/detector.hpp"

#include <chrono>

#include <tbb/parallel_invoke.h>
#include <opencv2/imgproc.hpp>

#include "core/map.hpp"
#include "core/trace.hpp"
#include "kernels/map_kernels.hpp"

namespace trailswarm {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// Times one stage into its StageTimes field (adding, for stages split over both halves) and,
// when tracing, records the span on the calling thread.
class StageScope {
 public:
  StageScope(const char* name, double& ms, Trace* trace, int frame)
      : name_(name), ms_(ms), trace_(trace), frame_(frame), start_(Clock::now()) {}
  ~StageScope() {
    const auto end = Clock::now();
    ms_ += std::chrono::duration<double, std::milli>(end - start_).count();
    if (trace_) trace_->span(name_, frame_, start_, end);
  }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  const char* name_;
  double& ms_;
  Trace* trace_;
  int frame_;
  Clock::time_point start_;
};

const Config& validated(const Config& config) {
  config.validate();
  return config;
}

}  // namespace

Detector::Stages::Stages(const Config& config)
    : config_(validated(config)),
      processing_size_(config.frame.processing_width, config.frame.processing_height),
      map_size_(config.frame.map_width, config.frame.map_height),
      ego_(config, processing_size_, map_size_),
      conspicuity_(config),
      appearance_(config),
      motion_(config),
      swarm_(config, map_size_.width, map_size_.height),
      field_(config, map_size_.width, map_size_.height),
      blobs_(map_size_.width, map_size_.height),
      trail_cues_(processing_size_, map_size_),
      trail_(config, map_size_.width, map_size_.height),
      processing_to_map_(kernels::make_resampling(processing_size_.width, processing_size_.height,
                                                  map_size_.width, map_size_.height, 3)),
      processing_scratch_(processing_to_map_.scratch_size()) {
  for (cv::Mat* m : {&prepared_.conspicuity_intensity, &prepared_.conspicuity_colour,
                     &backprojection_, &pheromone_[0], &pheromone_[1], &warped_field_, &saliency_,
                     &field_input_, &field_activation_})
    m->create(map_size_, CV_32F);
  reset();
}

void Detector::Stages::reset() {
  frame_index_ = 0;
  prepared_frames_ = 0;
  field_.reset();
  appearance_.reset();
  motion_.reset();
  trail_.reset();
  creation_band_ = {0, 0};
  for (cv::Mat* m :
       {&prepared_.conspicuity_intensity, &prepared_.conspicuity_colour, &backprojection_,
        &pheromone_[0], &pheromone_[1], &warped_field_, &saliency_, &field_activation_})
    m->setTo(0);
  last_conspicuity_ = {prepared_.conspicuity_intensity, prepared_.conspicuity_colour};
  result_ = FrameResult{};
  for (auto* points : {&result_.trail.centre, &result_.trail.left, &result_.trail.right})
    points->reserve(map_size_.height);  // one point per map row at most: no allocation later
}

const FrameResult& Detector::Stages::process(const cv::Mat& bgr) {
  prepare(bgr, prepared_);
  return finish(prepared_);
}

const FrameResult& Detector::Stages::process(const cv::Mat& bgr, const cv::Mat& external_saliency) {
  if (external_saliency.empty() || external_saliency.channels() != 1 ||
      (external_saliency.depth() != CV_32F && external_saliency.depth() != CV_8U))
    throw InputError(
        "process(): the external saliency map must be a non-empty CV_32FC1 or CV_8UC1 map");
  prepare(bgr, prepared_);
  return finish(prepared_, &external_saliency);
}

void Detector::Stages::prepare(const cv::Mat& bgr, PreparedFrame& frame) {
  prepare_input(bgr, frame);
  // A, the frame-only part of B, and C read only this frame (C also the previous one).
  tbb::parallel_invoke([&] { prepare_step(PrepareStep::kConspicuity, frame); },
                       [&] { prepare_step(PrepareStep::kAppearance, frame); },
                       [&] { prepare_step(PrepareStep::kMotion, frame); });
}

void Detector::Stages::prepare_input(const cv::Mat& bgr, PreparedFrame& frame) {
  if (bgr.empty()) throw InputError("process(): empty frame");
  if (bgr.type() != CV_8UC3)
    throw InputError("process(): expected an 8-bit 3-channel BGR frame (CV_8UC3), got " +
                     cv::typeToString(bgr.type()));
  if (bgr.total() > static_cast<std::size_t>(config_.frame.max_input_pixels))
    throw InputError("process(): " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                     " frame has more pixels than frame.max_input_pixels (" +
                     std::to_string(config_.frame.max_input_pixels) + ")");
  frame.start = Clock::now();
  frame.input_size = bgr.size();
  frame.times = StageTimes{};
  frame.index = prepared_frames_++;
  to_processing_size(bgr, frame.processing);
  ego_.fill(frame.processing);
}

void Detector::Stages::prepare_step(PrepareStep step, PreparedFrame& frame) {
  switch (step) {
    case PrepareStep::kConspicuity: {  // A: conspicuity maps
      const StageScope stage("A conspicuity", frame.times.conspicuity, trace_, frame.index);
      conspicuity_.compute(frame.processing, frame.conspicuity_intensity, frame.conspicuity_colour);
      ego_.clear(frame.conspicuity_intensity);
      ego_.clear(frame.conspicuity_colour);
      break;
    }
    case PrepareStep::kAppearance: {  // B: histogram bin of every map pixel
      const StageScope stage("B appearance bins", frame.times.appearance, trace_, frame.index);
      frame.map_bgr.create(map_size_, CV_8UC3);
      kernels::resample(byte_view(frame.processing), processing_to_map_, processing_scratch_.data(),
                        byte_span(frame.map_bgr));
      AppearanceModel::bin_indices(frame.map_bgr, frame.map_bins);
      if (config_.trail.enabled)
        trail_cues_.compute(frame.processing, frame.map_bgr, frame.map_bins, frame.trail_cues);
      break;
    }
    case PrepareStep::kMotion: {  // C: motion estimate H_{t-1 -> t}
      const StageScope stage("C motion", frame.times.motion, trace_, frame.index);
      frame.motion = motion_.estimate(frame.processing);
      break;
    }
  }
}

void Detector::Stages::to_processing_size(const cv::Mat& bgr, cv::Mat& processing) {
  if (bgr.size() == processing_size_) {
    bgr.copyTo(processing);
    return;
  }
  if (bgr.size() != resampled_input_size_) {
    resampled_input_size_ = bgr.size();
    input_to_processing_ = kernels::make_resampling(bgr.cols, bgr.rows, processing_size_.width,
                                                    processing_size_.height, 3);
    input_scratch_.resize(input_to_processing_.scratch_size());
  }
  processing.create(processing_size_, CV_8UC3);
  kernels::resample(byte_view(bgr), input_to_processing_, input_scratch_.data(),
                    byte_span(processing));
}

const FrameResult& Detector::Stages::finish(const PreparedFrame& frame,
                                            const cv::Mat* external_saliency) {
  FrameResult& r = result_;
  r.frame_index = frame_index_;
  r.input_size = frame.input_size;
  r.times = frame.times;
  r.times.swarm = r.times.field = r.times.output = r.times.learning = 0;
  const cv::Size input = frame.input_size;
  const cv::Mat& conspicuity_intensity = frame.conspicuity_intensity;
  const cv::Mat& conspicuity_colour = frame.conspicuity_colour;

  // B: back-projection through h_ref, as learned up to the previous frame (spec 8.3).
  {
    const StageScope stage("B backprojection", r.times.appearance, trace_, frame_index_);
    appearance_.backproject_bins(frame.map_bins, backprojection_);
    ego_.clear(backprojection_);
  }

  // C (cont.): motion-compensate the field, F~ = f(warp(U)).
  {
    const StageScope stage("C warp field", r.times.motion, trace_, frame_index_);
    r.homography = to_map_coordinates(frame.motion.homography, processing_size_, map_size_);
    r.motion_ok = frame.motion.ok;
    field_.warp(r.homography);
    field_.activation(warped_field_);
  }

  // D: the swarm. P^I = P^C = lambda F~, then 2n p-ants; S = (P^I + P^C) / 2.
  {
    const StageScope stage("D swarm", r.times.swarm, trace_, frame_index_);
    for (cv::Mat& p : pheromone_)
      kernels::scale(view(warped_field_), config_.swarm.lambda, span(p));
    last_conspicuity_ = {conspicuity_intensity, conspicuity_colour};
    if (external_saliency) {
      external_saliency->convertTo(external_, CV_32F,
                                   external_saliency->depth() == CV_8U ? 1 / 255.0 : 1.0);
      cv::resize(external_, saliency_, map_size_, 0, 0, cv::INTER_AREA);
      kernels::clamp01(view(saliency_), span(saliency_));
    } else if (config_.saliency == SaliencySource::kConspicuity) {
      kernels::average(view(conspicuity_intensity), view(conspicuity_colour), span(saliency_));
    } else {
      const SwarmFrame swarm_frame{{view(conspicuity_intensity), view(conspicuity_colour)},
                                   view(backprojection_),
                                   static_cast<std::uint32_t>(frame_index_),
                                   ego_.empty() ? nullptr : ego_.bottom().data(),
                                   creation_band_.first,
                                   creation_band_.width};
      swarm_.run(swarm_frame, {span(pheromone_[0]), span(pheromone_[1])});
      kernels::average(view(pheromone_[0]), view(pheromone_[1]), span(saliency_));
    }
    ego_.clear(saliency_);
  }

  // T: the trail as one shape, and whether there is a trail at all.
  bool present = true;
  if (config_.trail.enabled) {
    const StageScope stage("T trail", r.times.trail, trace_, frame_index_);
    const TrailEstimate& trail = trail_.update(
        {frame.trail_cues, saliency_, warped_field_, ego_, r.homography, featureless()});
    present = trail.present;
    trail_outputs(trail, input, r);
  }

  // E: the dynamic neural field integrates S (less of it outside the trail).
  {
    const StageScope stage("E field", r.times.field, trace_, frame_index_);
    evidence_ = config_.adaptive() && !appearance_.empty()
                    ? trail_evidence(saliency_, backprojection_, ego_.free_pixels())
                    : 1.0f;
    const bool weigh = config_.trail.enabled && config_.trail.field_outside < 1;
    if (weigh) trail_.weigh_outside(saliency_, config_.trail.field_outside, field_input_);
    field_.update(weigh ? field_input_ : saliency_, field_input_weight());
    field_.activation(field_activation_);
    ego_.clear(field_activation_);
  }

  // F: the biggest blob of F above the threshold.
  Blob blob;
  const double sx = static_cast<double>(input.width) / map_size_.width;
  const double sy = static_cast<double>(input.height) / map_size_.height;
  {
    const StageScope stage("F blob", r.times.output, trace_, frame_index_);
    double max_field = 0;
    cv::minMaxLoc(field_activation_, nullptr, &max_field);
    r.max_activation = static_cast<float>(max_field);
    blob = blobs_.extract(field_activation_, blob_threshold(r.max_activation), blob_mask_);
    if (!present) {  // no trail in view: no blob either
      blob = Blob{};
      fill_bytes(blob_mask_, 0);
    }
    r.found = blob.found;
    r.area_map_px = blob.area;
    r.area_input_px = blob.area * sx * sy;
    r.centroid_map = {blob.cx, blob.cy};
    r.centroid_input = blob.found
                           ? cv::Point2d((blob.cx + 0.5) * sx - 0.5, (blob.cy + 0.5) * sy - 0.5)
                           : cv::Point2d(-1, -1);
    r.orientation_deg = blob.found ? blob_orientation_deg(blob, sx, sy) : 0.0;
    if (!config_.trail.enabled) {
      const bool through_appearance =
          config_.output.region == RegionSource::kAppearance && config_.adaptive();
      r.region_area_map_px = blobs_.grow(through_appearance ? backprojection_ : field_activation_,
                                         config_.output.region_threshold, blob_mask_, region_mask_);
      // No colour model yet (the first frames, the base model): no evidence to be confident
      // in, though the field takes the whole input meanwhile.
      r.confidence = blob.found && !appearance_.empty() ? evidence_ : 0.0f;
    }
    r.region_area_input_px = r.region_area_map_px * sx * sy;
    r.heading_deg = trail_heading_deg(region_mask_, sx, sy);
    publish_masks(input, r);
  }

  // G: learn the trail's appearance when the blob is roughly centred (adaptive model only).
  {
    const StageScope stage("G learning", r.times.learning, trace_, frame_index_);
    r.learned = config_.adaptive() && present && learning_gate(blob);
    if (config_.trail.enabled && present) trail_.learn(frame.trail_cues, ego_);
    if (r.learned && config_.appearance.backprojection == Backprojection::kRatio) {
      region_margins(region_mask_, config_.appearance.margin, trail_core_, background_,
                     margin_scratch_);
      ego_.clear(background_);
      appearance_.learn_ratio(frame.map_bins, trail_core_, background_, r.max_activation);
    } else if (r.learned) {
      appearance_.learn(frame.processing, blob_mask_, r.max_activation);
    }
  }

  ++frame_index_;
  r.times.total = elapsed_ms(frame.start);
  return r;
}

void Detector::Stages::trail_outputs(const TrailEstimate& trail, cv::Size input, FrameResult& r) {
  const double sx = static_cast<double>(input.width) / map_size_.width;
  const double sy = static_cast<double>(input.height) / map_size_.height;
  TrailOutline& out = r.trail;
  out.present = trail.present;
  out.probability = trail.presence;
  out.answer_probability = trail.answer;
  out.centre.clear();
  out.left.clear();
  out.right.clear();
  out.median_left.clear();
  out.median_right.clear();
  out.curvature = 0;
  r.confidence = out.probability * out.answer_probability;
  creation_band_ = {0, 0};
  if (!trail.present) {
    region_mask_.create(map_size_, CV_8U);
    fill_bytes(region_mask_, 0);
    r.region_area_map_px = 0;
    return;
  }
  trail_.region().copyTo(region_mask_);
  r.region_area_map_px = cv::countNonZero(region_mask_);
  // Edges (pixel edges at map scale) to input pixels, clipped to the frame, bottom row first.
  const float width = static_cast<float>(map_size_.width);
  auto to_input = [&](float x, int row) {
    return cv::Point2f(static_cast<float>(std::clamp(x, 0.0f, width) * sx - 0.5),
                       static_cast<float>((row + 0.5) * sy - 0.5));
  };
  for (int k = static_cast<int>(trail.left.size()) - 1; k >= 0; --k) {
    const int row = trail.top_row + k;
    const cv::Point2f l = to_input(trail.left[k], row), rt = to_input(trail.right[k], row);
    out.left.push_back(l);
    out.right.push_back(rt);
    out.centre.push_back(0.5f * (l + rt));
    if (trail.median_left.empty()) continue;
    out.median_left.push_back(to_input(trail.median_left[k], row));
    out.median_right.push_back(to_input(trail.median_right[k], row));
  }
  out.curvature = centreline_curvature(out.centre);
  // P-ants of the next frame start on the middle of the trail's bottom span, as the frame
  // shows it (adaptive model).
  const float share = config_.trail.creation_share;
  if (config_.adaptive() && share > 0 && !trail.left.empty()) {
    const float l = std::clamp(trail.left.back(), 0.0f, width),
                rt = std::clamp(trail.right.back(), 0.0f, width);
    const float middle = 0.5f * (l + rt), half = 0.5f * share * (rt - l);
    int first = std::clamp(static_cast<int>(std::floor(middle - half)), 0, map_size_.width - 1);
    int end = std::clamp(static_cast<int>(std::ceil(middle + half)), first + 1, map_size_.width);
    // Within the bootstrap band where the two overlap.
    SwarmFrame next;
    next.frame_index = static_cast<std::uint32_t>(frame_index_ + 1);
    const SwarmPlan::Band bootstrap = swarm_.plan().band(map_size_.width, next);
    const int b0 = bootstrap.first, b1 = bootstrap.first + bootstrap.width;
    if (std::min(end, b1) > std::max(first, b0)) {
      first = std::max(first, b0);
      end = std::min(end, b1);
    }
    creation_band_ = {first, end - first};
  }
}

void Detector::Stages::publish_masks(cv::Size input, FrameResult& r) {
  const OutputMasks masks = config_.output.masks;
  if (masks == OutputMasks::kNone) {
    r.mask_map.release();
    r.region_map.release();
  } else {
    r.mask_map = blob_mask_;
    r.region_map = region_mask_;
  }
  if (masks == OutputMasks::kInput) {
    scale_mask_nearest(blob_mask_, r.mask_input, input);
    scale_mask_nearest(region_mask_, r.region_input, input);
  } else {
    r.mask_input.release();
    r.region_input.release();
  }
}

bool Detector::Stages::learning_gate(const Blob& blob) const {
  const AppearanceConfig& a = config_.appearance;
  if (!trailswarm::learning_gate(blob.found, blob.cx, map_size_.width, a.gate_width) ||
      evidence_ < a.gate_confidence)
    return false;
  if (a.gate_overlap <= 0 && a.gate_clearance <= 0) return true;  // nothing left to measure
  // Share of the blob inside the previous frame's blob warped to this one (F~ above the blob
  // threshold, relative: to F~'s peak, the previous F's), and the blob's distance to the vehicle.
  int inside = 0, previous = 0;
  float clearance = INFINITY;
  double warped_peak = 0;
  cv::minMaxLoc(warped_field_, nullptr, &warped_peak);
  const float threshold = blob_threshold(static_cast<float>(warped_peak));
  for (int y = 0; y < map_size_.height; ++y) {
    const std::uint8_t* in_blob = blob_mask_.ptr<std::uint8_t>(y);
    const float* warped = warped_field_.ptr<float>(y);
    const float* distance = ego_.clearance().ptr<float>(y);
    for (int x = 0; x < map_size_.width; ++x) {
      previous += warped[x] > threshold;
      if (!in_blob[x]) continue;
      inside += warped[x] > threshold;
      clearance = std::min(clearance, distance[x]);
    }
  }
  const bool overlaps = previous == 0 || inside >= a.gate_overlap * blob.area;  // (a cold start)
  return overlaps && clearance >= a.gate_clearance;
}

float Detector::Stages::blob_threshold(float peak) const {
  const OutputConfig& o = config_.output;
  return o.threshold_mode == BlobThreshold::kAbsolute ? o.threshold : o.threshold * peak;
}

bool Detector::Stages::featureless() const {
  double intensity_peak = 0, colour_peak = 0;
  cv::minMaxLoc(last_conspicuity_[0], nullptr, &intensity_peak);
  cv::minMaxLoc(last_conspicuity_[1], nullptr, &colour_peak);
  return intensity_peak <= 0 && colour_peak <= 0;
}

float Detector::Stages::field_input_weight() const {
  if (featureless()) return 0;  // no evidence at all
  if (config_.field.evidence == FieldEvidence::kNone) return 1;
  return evidence_weight(evidence_, config_.field.evidence_floor, config_.field.evidence_full);
}

DebugMaps Detector::Stages::debug_maps() const {
  return {last_conspicuity_[0], last_conspicuity_[1],
          backprojection_,      pheromone_[0],
          pheromone_[1],        saliency_,
          field_activation_,    config_.trail.enabled ? trail_.evidence() : cv::Mat()};
}

// The public face: each call goes to the stages.
Detector::Detector(const Config& config) : stages_(std::make_unique<Stages>(config)) {}
Detector::~Detector() = default;
Detector::Detector(Detector&& other) noexcept = default;
Detector& Detector::operator=(Detector&& other) noexcept = default;

const FrameResult& Detector::process(const cv::Mat& bgr) {
  return stages_->process(bgr);
}
const FrameResult& Detector::process(const cv::Mat& bgr, const cv::Mat& external_saliency) {
  return stages_->process(bgr, external_saliency);
}
void Detector::reset() {
  stages_->reset();
}
const Config& Detector::config() const {
  return stages_->config();
}
DebugMaps Detector::debug_maps() const {
  return stages_->debug_maps();
}

}  // namespace trailswarm
