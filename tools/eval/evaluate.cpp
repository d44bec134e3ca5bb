#include "tools/eval/evaluate.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <opencv2/imgproc.hpp>
#ifdef TRAILSWARM_HAVE_OPENCV_SALIENCY
#include <opencv2/saliency.hpp>
#endif

#include "pipeline/blob.hpp"
#include "pipeline/detector.hpp"
#include "tools/success_metric.hpp"

namespace trailswarm::eval {
namespace {

constexpr std::pair<Method, const char*> kMethods[] = {
    {Method::kAdaptive, "adaptive"},   {Method::kBase, "base"},
    {Method::kClassic, "classic"},     {Method::kOpencvSr, "opencv-sr"},
    {Method::kOpencvFg, "opencv-fg"},  {Method::kConstant, "constant"},
    {Method::kColourSeg, "colour-seg"}};
// Old names still accepted, each with the method it became.
constexpr std::pair<const char*, Method> kDeprecatedNames[] = {{"prior", Method::kConstant}};

// Only the swarm draws random numbers: the other methods give the same result for every seed.
bool uses_seed(Method method) {
  return method == Method::kAdaptive || method == Method::kBase;
}

Config method_config(const Variant& variant, int run) {
  Config config = variant.config;
  config.seed = static_cast<int>((static_cast<long long>(config.seed) + run) % 2147483648LL);
  config.model = variant.method == Method::kAdaptive ? Model::kAdaptive : Model::kBase;
  config.saliency =
      variant.method == Method::kClassic ? SaliencySource::kConspicuity : SaliencySource::kSwarm;
  config.output.masks = OutputMasks::kInput;  // scored at the frame's size
  return config;
}

// Distance from p to the nearest trail pixel, fraction of the width (0 on the trail, -1 without).
float centroid_error(cv::Point2d centroid, const cv::Mat& trail) {
  const cv::Point p(std::clamp(cvRound(centroid.x), 0, trail.cols - 1),
                    std::clamp(cvRound(centroid.y), 0, trail.rows - 1));
  if (trail.at<std::uint8_t>(p)) return 0;
  if (cv::countNonZero(trail) == 0) return -1;
  cv::Mat distance;
  cv::distanceTransform(~trail, distance, cv::DIST_L2, cv::DIST_MASK_5);
  return distance.at<float>(p) / trail.cols;
}

// Each map's mass on the trail over its total, with the trail as a per-pixel share at map size.
void score_evidence(const DebugMaps& maps, const cv::Mat& trail, FrameOutcome& o) {
  const cv::Mat* list[] = {&maps.conspicuity_intensity,
                           &maps.conspicuity_colour,
                           &maps.backprojection,
                           &maps.pheromone_intensity,
                           &maps.pheromone_colour,
                           &maps.saliency,
                           &maps.field};
  cv::Mat share;
  cv::resize(trail, share, list[0]->size(), 0, 0, cv::INTER_AREA);
  share.convertTo(share, CV_32F, 1.0 / 255);
  o.trail_share = static_cast<float>(cv::mean(share)[0]);
  for (std::size_t i = 0; i < kEvidenceMaps.size(); ++i) {
    const double total = cv::sum(*list[i])[0];
    if (total > 0) o.evidence[i] = static_cast<float>(list[i]->dot(share) / total);
  }
}

// The centroid of a non-empty mask's pixels.
cv::Point2d centroid_of(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

// vehicle: CV_8U at frame size, 255 on the ego vehicle, or empty.
MethodFrame constant_frame(cv::Size size, const cv::Mat& vehicle) {
  MethodFrame f;
  f.blob = cv::Mat::zeros(size, CV_8UC1);
  cv::ellipse(f.blob, cv::Point(size.width / 2, size.height * 3 / 4),
              cv::Size(cvRound(0.04 * size.width), cvRound(0.05 * size.height)), 0, 0, 360, 255,
              cv::FILLED);
  if (!vehicle.empty()) f.blob.setTo(0, vehicle);
  f.region = f.blob;
  f.found = cv::countNonZero(f.blob) > 0;
  if (f.found) f.centroid = centroid_of(f.blob);
  f.heading = 0.0;
  return f;
}

// The classic alternative (see evaluate.hpp), written plainly with OpenCV. The vehicle (CV_8U at
// frame size, 255 on it, or empty) takes no part in the patch's histogram nor in the region.
class ColourSegmentation {
 public:
  MethodFrame segment(const cv::Mat& bgr, const cv::Mat& vehicle) {
    cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
    const cv::Rect patch(cvRound(0.4 * bgr.cols), cvRound(0.75 * bgr.rows), cvRound(0.2 * bgr.cols),
                         cvRound(0.15 * bgr.rows));
    const int channels[] = {0, 1}, bins[] = {12, 8};  // the detector's histogram
    const float hue[] = {0, 180}, saturation[] = {0, 256};
    const float* ranges[] = {hue, saturation};
    const cv::Mat patch_hsv = hsv_(patch);
    const cv::Mat patch_free = vehicle.empty() ? cv::Mat() : cv::Mat(~vehicle(patch));
    cv::calcHist(&patch_hsv, 1, channels, patch_free, histogram_, 2, bins, ranges);
    cv::normalize(histogram_, histogram_, 0, 255, cv::NORM_MINMAX);
    cv::calcBackProject(&hsv_, 1, channels, histogram_, likelihood_, ranges);
    cv::threshold(likelihood_, mask_, kThreshold, 255, cv::THRESH_BINARY);
    const cv::Mat round = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
    cv::morphologyEx(mask_, mask_, cv::MORPH_OPEN, round);
    cv::morphologyEx(mask_, mask_, cv::MORPH_CLOSE, round);
    if (!vehicle.empty()) mask_.setTo(0, vehicle);
    const int count = cv::connectedComponents(mask_, labels_, 8, CV_32S);
    std::vector<bool> touches(count, false);
    for (int y = patch.y; y < patch.y + patch.height; ++y)
      for (int x = patch.x; x < patch.x + patch.width; ++x) touches[labels_.at<int>(y, x)] = true;
    MethodFrame f;
    f.region = cv::Mat::zeros(bgr.size(), CV_8UC1);
    for (int y = 0; y < bgr.rows; ++y)
      for (int x = 0; x < bgr.cols; ++x) {
        const int label = labels_.at<int>(y, x);
        if (label > 0 && touches[label]) f.region.at<std::uint8_t>(y, x) = 255;
      }
    f.blob = f.region;
    f.found = cv::countNonZero(f.region) > 0;
    if (f.found) f.centroid = centroid_of(f.region);
    f.heading = trail_heading_deg(f.region);
    return f;
  }

 private:
  static constexpr double kThreshold = 25;  // of the back-projection's 0-255
  cv::Mat hsv_, histogram_, likelihood_, mask_, labels_;
};

std::string not_built_message(Method method) {
  return std::string("method '") + method_name(method) +
         "' was not built: this trailswarm was configured without OpenCV contrib's saliency "
         "module (install libopencv-contrib-dev and reconfigure with "
         "-DTRAILSWARM_WITH_OPENCV_CONTRIB=ON)";
}

#ifdef TRAILSWARM_HAVE_OPENCV_SALIENCY
// OpenCV's static saliency of the frame at twice the map size, min-max scaled to [0,1].
class OpencvSaliency {
 public:
  OpencvSaliency(Method method, cv::Size size) : size_(size) {
    if (method == Method::kOpencvSr)
      algorithm_ = cv::saliency::StaticSaliencySpectralResidual::create();
    else
      algorithm_ = cv::saliency::StaticSaliencyFineGrained::create();
  }
  const cv::Mat& compute(const cv::Mat& bgr) {
    cv::resize(bgr, resized_, size_, 0, 0, cv::INTER_AREA);
    if (!algorithm_->computeSaliency(resized_, raw_))
      throw std::runtime_error("OpenCV saliency failed on a frame");
    raw_.convertTo(map_, CV_32F);
    cv::normalize(map_, map_, 0, 1, cv::NORM_MINMAX);
    return map_;
  }

 private:
  cv::Size size_;
  cv::Ptr<cv::saliency::StaticSaliency> algorithm_;
  cv::Mat resized_, raw_, map_;
};
#else
// parse_methods refuses these methods; a Variant made in code that names one fails here.
struct OpencvSaliency {
  OpencvSaliency(Method method, cv::Size) {
    throw std::invalid_argument(not_built_message(method));
  }
  const cv::Mat& compute(const cv::Mat& bgr) { return bgr; }
};
#endif

}  // namespace

FrameOutcome score(const MethodFrame& frame, const cv::Mat& trail) {
  const int blob_area = frame.found ? cv::countNonZero(frame.blob) : 0;
  FrameOutcome o;
  o.found = blob_area > 0;
  if (frame.heading) o.heading = static_cast<float>(*frame.heading);
  o.confidence = frame.confidence;
  o.trail_cues = frame.trail_cues;
  if (o.found) {
    o.area = static_cast<float>(blob_area);
    o.cx = static_cast<float>(frame.centroid.x);
    o.cy = static_cast<float>(frame.centroid.y);
  }
  if (trail.empty()) return o;
  const FrameScore s = score_frame(frame.blob, frame.found, trail);
  o.counted = s.counted;
  o.success = s.success;
  o.inside_fraction = static_cast<float>(s.inside_fraction);
  const double trail_area = cv::countNonZero(trail);
  if (const auto t = trail_heading_deg(trail)) o.trail_heading = *t;
  if (!std::isnan(o.trail_heading))
    o.heading_error = frame.heading ? std::min(90.0f, std::fabs(o.heading - o.trail_heading)) : 90;
  if (frame.maps) score_evidence(*frame.maps, trail, o);
  if (!o.found) return o;
  o.centroid_error = centroid_error(frame.centroid, trail);
  cv::Mat on_trail;
  if (trail_area > 0) {
    cv::bitwise_and(frame.blob, trail, on_trail);
    o.coverage = static_cast<float>(cv::countNonZero(on_trail) / trail_area);
  }
  const double region_area = cv::countNonZero(frame.region);
  if (region_area > 0) {
    cv::bitwise_and(frame.region, trail, on_trail);
    const double intersection = cv::countNonZero(on_trail);
    o.precision = static_cast<float>(intersection / region_area);
    o.iou = static_cast<float>(intersection / (region_area + trail_area - intersection));
  }
  return o;
}

std::vector<Method> parse_methods(const std::string& list, const Notice& notice) {
  std::vector<Method> methods;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    std::string name = list.substr(begin, end - begin);
    for (const auto& [old_name, method] : kDeprecatedNames) {
      if (name != old_name) continue;
      name = method_name(method);
      if (notice)
        notice("method '" + std::string(old_name) + "' is deprecated: use '" + name + "'");
    }
    const auto it = std::find_if(std::begin(kMethods), std::end(kMethods),
                                 [&](const auto& m) { return name == m.second; });
    if (it == std::end(kMethods)) {
      std::string known;
      for (const auto& [m, n] : kMethods) known += (known.empty() ? "" : ", ") + std::string(n);
      throw std::invalid_argument("unknown method '" + name + "' (" + known + ")");
    }
    if (!method_built(it->first)) throw std::invalid_argument(not_built_message(it->first));
    if (std::find(methods.begin(), methods.end(), it->first) != methods.end())
      throw std::invalid_argument("method '" + name + "' listed twice");
    methods.push_back(it->first);
    begin = end + 1;
  }
  return methods;
}

bool method_built(Method method) {
#ifdef TRAILSWARM_HAVE_OPENCV_SALIENCY
  constexpr bool kOpencvSaliency = true;
#else
  constexpr bool kOpencvSaliency = false;
#endif
  return kOpencvSaliency || (method != Method::kOpencvSr && method != Method::kOpencvFg);
}

std::string built_methods() {
  std::string list;
  for (const auto& [m, name] : kMethods) {
    if (!method_built(m)) continue;
    if (!list.empty()) list += ',';
    list += name;
  }
  return list;
}

bool uses_config(Method method) {
  return method != Method::kConstant && method != Method::kColourSeg;
}

const char* method_name(Method method) {
  for (const auto& [m, name] : kMethods)
    if (m == method) return name;
  return "?";
}

std::vector<FrameOutcome> run_variant(const Sequence& sequence, const Variant& variant, int run,
                                      const FrameObserver& observer) {
  std::vector<FrameOutcome> outcomes;
  const cv::Mat& vehicle = sequence.ego_mask;
  cv::Mat trail_seen;
  auto record = [&](std::size_t t, const MethodFrame& frame) {
    const cv::Mat no_mask;
    const cv::Mat& trail = sequence.trails.empty() ? no_mask : sequence.trails[t];
    if (vehicle.empty()) {
      outcomes.push_back(score(frame, trail));
    } else {  // the vehicle's pixels take no part in the score
      MethodFrame seen = frame;
      if (!frame.blob.empty()) seen.blob = frame.blob & ~vehicle;
      if (!frame.region.empty()) seen.region = frame.region & ~vehicle;
      if (!trail.empty()) trail_seen = trail & ~vehicle;
      outcomes.push_back(score(seen, trail.empty() ? no_mask : trail_seen));
    }
    FrameOutcome& o = outcomes.back();
    o.view_frame = sequence.view_frame.empty() ? static_cast<int>(t) : sequence.view_frame[t];
    o.near_x = near_position(frame.centreline, sequence.frames[t].size(),
                             sequence.to_still.empty() ? nullptr : &sequence.to_still[t]);
    if (observer) observer(static_cast<int>(t), frame);
  };
  // The baselines' centreline is their region's.
  auto record_baseline = [&](std::size_t t, MethodFrame frame) {
    frame.centreline = region_centreline(frame.region);
    record(t, frame);
  };
  if (variant.method == Method::kConstant) {
    for (std::size_t t = 0; t < sequence.frames.size(); ++t)
      record_baseline(t, constant_frame(sequence.frames[t].size(), vehicle));
    return outcomes;
  }
  if (variant.method == Method::kColourSeg) {
    ColourSegmentation segmentation;
    for (std::size_t t = 0; t < sequence.frames.size(); ++t)
      record_baseline(t, segmentation.segment(sequence.frames[t], vehicle));
    return outcomes;
  }
  Config config = method_config(variant, run);
  config.frame.ego_mask = sequence.ego_mask_file;
  Detector detector(config);
  const bool external = variant.method == Method::kOpencvSr || variant.method == Method::kOpencvFg;
  std::optional<OpencvSaliency> saliency;
  if (external)
    saliency.emplace(variant.method,
                     cv::Size(2 * config.frame.map_width, 2 * config.frame.map_height));
  for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
    const cv::Mat& image = sequence.frames[t];
    const FrameResult& r =
        external ? detector.process(image, saliency->compute(image)) : detector.process(image);
    const DebugMaps maps = detector.debug_maps();
    MethodFrame frame;
    frame.found = r.found;
    frame.blob = r.mask_input;
    frame.region = r.region_input;
    frame.centroid = r.centroid_input;
    frame.heading = r.heading_deg;
    frame.confidence = r.confidence;
    if (config.trail.enabled) frame.trail_cues = DetectorAccess::stages(detector).trail().cues;
    frame.centreline = config.trail.enabled ? r.trail.centre : region_centreline(r.region_input);
    frame.maps = &maps;
    record(t, frame);
  }
  return outcomes;
}

Results evaluate(const std::vector<SequenceSpec>& specs, const std::vector<Variant>& variants,
                 int runs, bool progress) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Results results;
  for (const SequenceSpec& spec : specs) results.sequences.push_back(spec.name);
  for (const Variant& variant : variants) results.variants.push_back(variant.label);
  results.runs = runs;
  const int per_sequence = static_cast<int>(variants.size()) * runs;
  results.units.resize(specs.size() * per_sequence);
  results.sides.resize(specs.size());
  // Units to compute: every run of a seeded method, run 0 of the others (copied to every run).
  std::vector<int> jobs;
  for (int u = 0; u < per_sequence; ++u)
    if (u % runs == 0 || uses_seed(variants[u / runs].method)) jobs.push_back(u);
  std::atomic<int> done{0};
  std::mutex report;
  double last_report = 0;
  tbb::parallel_for(0, static_cast<int>(specs.size()), [&](int s) {
    const Sequence sequence = specs[s].load();
    results.sides[s] = sequence.side;
    auto* units = &results.units[s * per_sequence];
    // Isolated: a thread waiting here takes no other sequence, so at most one is loaded per thread.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(0, static_cast<int>(jobs.size()), [&](int j) {
        const int u = jobs[j];
        units[u] = run_variant(sequence, variants[u / runs], u % runs);
      });
    });
    for (int u = 0; u < per_sequence; ++u)
      if (u % runs != 0 && !uses_seed(variants[u / runs].method)) units[u] = units[u - u % runs];
    const int n = ++done;
    const std::lock_guard lock(report);
    if (progress && (elapsed() - last_report > 10 || n == static_cast<int>(specs.size()))) {
      last_report = elapsed();
      std::fprintf(stderr, "eval: %d/%zu sequences, %.0f s\n", n, specs.size(), last_report);
    }
  });
  results.seconds = elapsed();
  return results;
}

}  // namespace trailswarm::eval
