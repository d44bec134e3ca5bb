// The methods compared by `trailswarm eval` and the run of every (sequence, variant, run) unit.
//
//   adaptive   the detector, adaptive model (config.model = adaptive, saliency = swarm)
//   base       the detector, non-adaptive model (model = base)
//   classic    the same field fed with S = (C^I + C^C) / 2, no swarm (saliency = conspicuity)
//   opencv-sr  cv::saliency::StaticSaliencySpectralResidual on the frame at twice the map size
//              (320x240), min-max scaled to [0,1] per frame and fed to the same field and blob
//              rule (Detector::process with an external saliency map)
//   opencv-fg  the same with cv::saliency::StaticSaliencyFineGrained
//              (both built only with OpenCV contrib's saliency module: method_built)
//   constant   a constant blob and region: the ellipse centred at (0.5 W, 0.75 H) with semi-axes
//              0.04 W and 0.05 H (0.6% of the frame), where the YCOR labels put the trail most
//              often, above the vehicle hood (the bottom 10% of the image in a quarter of the
//              stills); heading 0 (straight ahead)
//   colour-seg the classic alternative, per frame and without tracking: the H-S histogram of a
//              bottom-centre patch back-projected over the frame, thresholded, and the connected
//              region touching the patch as blob and region
// With an ego vehicle (Sequence::ego_mask) every method is given it: the detector's methods as
// frame.ego_mask, constant loses the ellipse's vehicle pixels (its centroid is the rest's),
// colour-seg leaves them out of its patch histogram and its region.
// Every unit is deterministic: run r uses the detector seed config.seed + r. Only the swarm
// (adaptive, base) draws random numbers; the other methods are run once and their result is
// reported for every run.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>
#include <trailswarm/types.hpp>

#include "pipeline/trail_model.hpp"
#include "tools/eval/dataset.hpp"

namespace trailswarm::eval {

// The presence cues of a method without them (the baselines, or the trail model off).
inline PresenceCues nan_cues() {
  PresenceCues c;
  c.fill(NAN);
  return c;
}

enum class Method { kAdaptive, kBase, kClassic, kOpencvSr, kOpencvFg, kConstant, kColourSeg };
// Told of a deprecated method name, with the name to use instead.
using Notice = std::function<void(const std::string&)>;
// A comma-separated list; throws std::invalid_argument naming an unknown method or one that
// this build does not have. A deprecated name (prior: constant) is its new method's, told to
// `notice`.
std::vector<Method> parse_methods(const std::string& list, const Notice& notice = {});
const char* method_name(Method method);
// False for opencv-sr and opencv-fg in a build without OpenCV contrib's saliency module.
bool method_built(Method method);
// Every method this build has, comma-separated: the default of `trailswarm eval --methods`.
std::string built_methods();
// Whether the method runs the detector, and so depends on the configuration.
bool uses_config(Method method);

// One column of the report: a method with a configuration.
struct Variant {
  std::string label;
  Method method = Method::kAdaptive;
  Config config;  // the method sets model and saliency itself
};

// The maps whose mass on the trail the evidence diagnostic reports, in DebugMaps order.
constexpr std::array<const char*, 7> kEvidenceMaps = {"C^I", "C^C", "B", "P^I", "P^C", "S", "F"};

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
  float iou = 0;              // region with the trail (0 without a region)
  float precision = 0;        // share of the region on the trail (0 without a region)
  float coverage = 0;         // share of the trail under the blob (0 without a blob or trail)
  float heading = NAN;        // the method's heading, degrees (NaN without one)
  float trail_heading = NAN;  // the trail's centreline heading (NaN: fewer than 5 rows)
  // |heading - trail_heading| clamped to 90, and 90 without a heading; NaN without a trail one.
  float heading_error = NAN;
  float confidence = NAN;  // the detector's confidence (NaN for the baselines)
  // The trail model's presence cues (TrailEstimate::cues; NaN for the baselines or without it).
  PresenceCues trail_cues = nan_cues();
  int view_frame = 0;  // frames since the view began (Sequence::view_frame)
  // Where the method's trail is: its centreline's mean x over the lower third of the rows, as a
  // fraction of the still's width (side.hpp; NaN without a centreline there).
  float near_x = NAN;
  // Per map of kEvidenceMaps: its mass on the trail over its total (NaN for an empty map or a
  // method without maps); and the trail's share of the map area.
  std::array<float, kEvidenceMaps.size()> evidence;
  float trail_share = NAN;
  FrameOutcome() { evidence.fill(NAN); }
};

// What a method gives for one frame, at frame size.
struct MethodFrame {
  bool found = false;
  cv::Mat blob, region;  // CV_8U, 255 inside; the score counts their pixels
  cv::Point2d centroid{-1, -1};
  std::optional<double> heading;
  float confidence = NAN;
  PresenceCues trail_cues = nan_cues();
  const DebugMaps* maps = nullptr;  // the detector's maps (nullptr for the plain baselines)
  // The trail's centreline, frame pixels, bottom first: the trail model's (the detector; its
  // region's with the trail model off) or the region's rows' mean columns (the baselines).
  std::vector<cv::Point2f> centreline;
};

// Scores one frame against its trail mask (CV_8U, frame size). Without a mask (empty: redtail:)
// only what the method gave is recorded: found, area, centroid, heading, confidence and cues.
FrameOutcome score(const MethodFrame& frame, const cv::Mat& trail);

// Per frame, for the gallery: the frame index and what the method gave.
using FrameObserver = std::function<void(int t, const MethodFrame& frame)>;

std::vector<FrameOutcome> run_variant(const Sequence& sequence, const Variant& variant, int run,
                                      const FrameObserver& observer = {});

struct Results {
  std::vector<std::string> sequences;      // names, in selection order
  std::vector<std::string> variants;       // labels
  std::vector<std::optional<Side>> sides;  // per sequence, Sequence::side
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
