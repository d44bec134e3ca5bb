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
#include <opencv2/saliency.hpp>

#include "pipeline/detector.hpp"
#include "tools/evaluation.hpp"

namespace trailswarm::eval {
namespace {

constexpr std::pair<Method, const char*> kMethods[] = {
    {Method::kAdaptive, "adaptive"},  {Method::kBase, "base"},
    {Method::kClassic, "classic"},    {Method::kOpencvSr, "opencv-sr"},
    {Method::kOpencvFg, "opencv-fg"}, {Method::kPrior, "prior"}};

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
  return config;
}

FrameOutcome score(const cv::Mat& blob, bool found, const cv::Mat& trail, cv::Point2d centroid,
                   double area) {
  const FrameScore s = score_frame(blob, found, trail);
  FrameOutcome o;
  o.counted = s.counted;
  o.found = found;
  o.success = s.success;
  o.inside_fraction = static_cast<float>(s.inside_fraction);
  if (!found) return o;
  o.area = static_cast<float>(area);
  o.cx = static_cast<float>(centroid.x);
  o.cy = static_cast<float>(centroid.y);
  const cv::Point p(std::clamp(cvRound(centroid.x), 0, trail.cols - 1),
                    std::clamp(cvRound(centroid.y), 0, trail.rows - 1));
  if (trail.at<std::uint8_t>(p)) {
    o.centroid_error = 0;
  } else if (cv::countNonZero(trail) > 0) {
    cv::Mat distance;
    cv::distanceTransform(~trail, distance, cv::DIST_L2, cv::DIST_MASK_5);
    o.centroid_error = distance.at<float>(p) / trail.cols;
  }
  return o;
}

std::vector<FrameOutcome> run_prior(const Sequence& sequence, const FrameObserver& observer) {
  std::vector<FrameOutcome> outcomes;
  cv::Mat blob;
  for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
    const cv::Size size = sequence.frames[t].size();
    if (blob.size() != size) {
      blob = cv::Mat::zeros(size, CV_8UC1);
      cv::ellipse(blob, cv::Point(size.width / 2, size.height * 3 / 4),
                  cv::Size(cvRound(0.04 * size.width), cvRound(0.05 * size.height)), 0, 0, 360, 255,
                  cv::FILLED);
    }
    outcomes.push_back(score(blob, true, sequence.trails[t], {0.5 * size.width, 0.75 * size.height},
                             cv::countNonZero(blob)));
    if (observer) observer(static_cast<int>(t), blob, cv::Mat());
  }
  return outcomes;
}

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

}  // namespace

std::vector<Method> parse_methods(const std::string& list) {
  std::vector<Method> methods;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    const auto it = std::find_if(std::begin(kMethods), std::end(kMethods),
                                 [&](const auto& m) { return name == m.second; });
    if (it == std::end(kMethods))
      throw std::invalid_argument("unknown method '" + name +
                                  "' (adaptive, base, classic, opencv-sr, opencv-fg, prior)");
    if (std::find(methods.begin(), methods.end(), it->first) != methods.end())
      throw std::invalid_argument("method '" + name + "' listed twice");
    methods.push_back(it->first);
    begin = end + 1;
  }
  return methods;
}

const char* method_name(Method method) {
  for (const auto& [m, name] : kMethods)
    if (m == method) return name;
  return "?";
}

std::vector<FrameOutcome> run_variant(const Sequence& sequence, const Variant& variant, int run,
                                      const FrameObserver& observer) {
  if (variant.method == Method::kPrior) return run_prior(sequence, observer);
  const Config config = method_config(variant, run);
  Detector detector(config);
  const bool external = variant.method == Method::kOpencvSr || variant.method == Method::kOpencvFg;
  std::optional<OpencvSaliency> saliency;
  if (external)
    saliency.emplace(variant.method,
                     cv::Size(2 * config.frame.map_width, 2 * config.frame.map_height));
  std::vector<FrameOutcome> outcomes;
  for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
    const cv::Mat& frame = sequence.frames[t];
    const FrameResult& r =
        external ? detector.process(frame, saliency->compute(frame)) : detector.process(frame);
    outcomes.push_back(
        score(r.mask_input, r.found, sequence.trails[t], r.centroid_input, r.area_input_px));
    if (observer) observer(static_cast<int>(t), r.mask_input, detector.debug_maps().field);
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
  // Units to compute: every run of a seeded method, run 0 of the others (copied to every run).
  std::vector<int> jobs;
  for (int u = 0; u < per_sequence; ++u)
    if (u % runs == 0 || uses_seed(variants[u / runs].method)) jobs.push_back(u);
  std::atomic<int> done{0};
  std::mutex report;
  double last_report = 0;
  tbb::parallel_for(0, static_cast<int>(specs.size()), [&](int s) {
    const Sequence sequence = specs[s].load();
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
