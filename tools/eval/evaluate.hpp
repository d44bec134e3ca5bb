// The methods compared by `trailswarm eval` and the run of every (sequence, variant, run) unit.
//
//   adaptive   the detector, adaptive model (config.model = adaptive, saliency = swarm)
//   base       the detector, non-adaptive model (model = base)
//   classic    the same field fed with S = (C^I + C^C) / 2, no swarm (saliency = conspicuity)
//   opencv-sr  cv::saliency::StaticSaliencySpectralResidual on the frame at twice the map size
//              (320x240), min-max scaled to [0,1] per frame and fed to the same field and blob
//              rule (Detector::process with an external saliency map)
//   opencv-fg  the same with cv::saliency::StaticSaliencyFineGrained
//   prior      a constant blob: the ellipse centred at (0.5 W, 0.75 H) with semi-axes 0.04 W and
//              0.05 H (0.6% of the frame), where the YCOR labels put the trail most often, above
//              the vehicle hood (the bottom 10% of the image in a quarter of the stills)
// Every unit is deterministic: run r uses the detector seed config.seed + r. Only the swarm
// (adaptive, base) draws random numbers; the other methods are run once and their result is
// reported for every run.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/config.hpp"
#include "core/types.hpp"
#include "tools/eval/dataset.hpp"

namespace trailswarm::eval {

enum class Method { kAdaptive, kBase, kClassic, kOpencvSr, kOpencvFg, kPrior };
// A comma-separated list; throws std::invalid_argument naming an unknown method.
std::vector<Method> parse_methods(const std::string& list);
const char* method_name(Method method);

// One column of the report: a method with a configuration.
struct Variant {
  std::string label;
  Method method = Method::kAdaptive;
  Config config;  // the method sets model and saliency itself
};

struct FrameOutcome {
  bool counted = false;       // the ground truth holds at least 1% trail
  bool found = false;         // a blob exists
  bool success = false;       // counted, found and the blob entirely on the trail
  float inside_fraction = 0;  // share of the blob on the trail
  float area = 0;             // blob area, frame pixels
  float cx = -1, cy = -1;     // blob centroid, frame pixels
  // Distance from the centroid to the nearest trail pixel, fraction of the frame width
  // (0 when the centroid is on the trail; -1 without a blob or without trail).
  float centroid_error = -1;
};

// Per frame, for the gallery: the frame index, the blob mask at frame size, and the field
// (CV_32F map, empty for the prior).
using FrameObserver = std::function<void(int t, const cv::Mat& blob, const cv::Mat& field)>;

std::vector<FrameOutcome> run_variant(const Sequence& sequence, const Variant& variant, int run,
                                      const FrameObserver& observer = {});

struct Results {
  std::vector<std::string> sequences;  // names, in selection order
  std::vector<std::string> variants;   // labels
  int runs = 1;
  std::vector<std::vector<FrameOutcome>> units;  // [(s * variants + v) * runs + r]
  double seconds = 0;                            // wall time

  const std::vector<FrameOutcome>& unit(std::size_t s, std::size_t v, int r) const {
    return units[(s * variants.size() + v) * runs + r];
  }
};

// Loads every sequence and runs every variant `runs` times on it, in parallel (oneTBB) over
// sequences and units; the results do not depend on the thread count. progress: a line on
// stderr now and then.
Results evaluate(const std::vector<SequenceSpec>& specs, const std::vector<Variant>& variants,
                 int runs, bool progress);

}  // namespace trailswarm::eval
