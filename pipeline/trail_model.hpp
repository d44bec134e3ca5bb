// Stage T: the trail as one shape (docs/architecture.md, "The trail model"). A strip that enters
// the map at its bottom edge and narrows towards an apex, with a bent centreline, is fitted to a
// per-pixel evidence map E each frame: the log-likelihood ratio of trail against background of
// each pixel's colour, brightness and texture (histograms learned from the shape's interior
// against what lies beside it), plus the swarm's pheromone S. The best shapes of the previous
// frame, warped by the frame's homography, and a coarse grid of new ones are scored from row
// prefix sums of E and refined by a pattern search; each row's edges are then refined by
// dynamic programming. A calibrated presence probability, from how well the shape separates
// the trail from its flanks and how consistent it is with the previous frame, says whether a
// trail is in view at all.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>

#include "core/aligned.hpp"
#include "core/map.hpp"
#include "kernels/resample_kernels.hpp"
#include "kernels/trail_kernels.hpp"
#include "pipeline/ego_mask.hpp"

namespace trailswarm {

// The per-pixel cues of one frame at map size, from the frame alone (computed while stage A
// runs): CV_8UC4, per pixel its hue-saturation bin (AppearanceModel::bin_indices), brightness
// level (max(b, g, r) / 32), fine texture level (the grey standard deviation of the processing
// pixels under it) and coarse texture level (the grey gradient at map size).
class TrailCues {
 public:
  static constexpr int kColourBins = 96, kLevels = 8;

  TrailCues(cv::Size processing, cv::Size map);
  // processing: CV_8UC3 at processing size; map_bgr and map_bins its map-size image and bins.
  void compute(const cv::Mat& processing, const cv::Mat& map_bgr, const cv::Mat& map_bins,
               cv::Mat& cues);

 private:
  kernels::Resampling to_map_;
  AlignedVector<float> scratch_;
  cv::Mat grey_, square_, grey_mean_, square_mean_;  // processing size, then map size
};

// A trail hypothesis in map coordinates, as the score's kernel takes it
// (kernels/trail_kernels.hpp).
using TrailShape = kernels::TrailShape;

// The presence cues, in TrailEstimate::cues order: the evidence's mean contrast between the
// interior and the flanks; the flanks' fine texture level minus the interior's; the share of S
// inside; the overlap (IoU) with the previous frame's shape warped to this one; the share of
// the bottom row covered; the Bhattacharyya coefficient of the interior's colours and the
// learned trail colours (0 before learning); the interior's mean evidence; 1 once learned; the
// Bhattacharyya coefficient of the interior's and the flanks' colours (0 without flanks); the
// interior's share of vegetation colours (is_vegetation_bin); the flanks' share less the
// interior's (0 without flanks).
constexpr std::array<const char*, 11> kPresenceCues = {
    "contrast", "texture", "pheromone",  "overlap",    "bottom",        "agreement",
    "interior", "learned", "similarity", "vegetation", "greener_flanks"};
using PresenceCues = std::array<float, kPresenceCues.size()>;

// What the trail model found in one frame.
struct TrailEstimate {
  TrailShape shape;
  int top_row = 0;                 // first row of the trail (map rows top_row .. h - 1)
  std::vector<float> left, right;  // refined edges of rows top_row .. h - 1 (unclipped)
  // The grass median of a two-track trail, left to right edges of the same rows, not part of
  // the region; empty when the trail has none.
  std::vector<float> median_left, median_right;
  float presence = 0;  // probability that a trail is in view
  bool present = false;
  // Probability that the paper's blob lies on the trail, given a trail is in view (trail.answer_*).
  float answer = 0;
  PresenceCues cues{};  // the frame's presence cues (kPresenceCues, docs/model.md "Presence")
};

class TrailModel {
 public:
  TrailModel(const Config& config, int map_width, int map_height);

  void reset();
  // Forgets the learned appearance (keeps tracking the shape).
  void forget();
  bool learned() const { return learned_; }
  const TrailEstimate& estimate() const { return estimate_; }

  // What one frame gives the trail model.
  struct Inputs {
    const cv::Mat& cues;      // TrailCues, CV_8UC4
    const cv::Mat& saliency;  // S, CV_32F
    const cv::Mat& field;     // the previous field moved with the camera, F~, CV_32F
    const EgoMask& vehicle;   // its pixels take no part
    cv::Matx33d homography;   // previous -> current map coordinates
    bool featureless;         // the frame has no structure at all: no trail can be present
  };
  const TrailEstimate& update(const Inputs& in);
  // The last update's shape filled row by row (CV_8U, 255 inside), whether or not a trail is
  // judged present (the detector reports it only when one is).
  const cv::Mat& region() const { return region_; }
  // E of the last update (CV_32F), for the mosaic.
  const cv::Mat& evidence() const { return evidence_; }
  // out = map inside the last update's region (all of it when no trail is present: nothing
  // to weigh by), weight * map outside it.
  void weigh_outside(const cv::Mat& map, float weight, cv::Mat& out) const;
  // Learns the trail's appearance from the last update's interior against its surroundings
  // (call when the trail is present).
  void learn(const cv::Mat& cues, const EgoMask& vehicle);

 private:
  // The learned histograms, each of two cues together: the colour-brightness bin (colour *
  // kLevels + brightness) and the texture bin (fine * kLevels + coarse level). The cues of a pair
  // are not independent (a shaded trail and dark vegetation share a brightness, a bright trail
  // and the sky a colour), and a ratio for each cue counted what they share twice.
  static constexpr int kColourBrightnessBins = TrailCues::kColourBins * TrailCues::kLevels;
  static constexpr int kTextureBins = TrailCues::kLevels * TrailCues::kLevels;
  static constexpr std::array<int, 2> kHistogramBins = {kColourBrightnessBins, kTextureBins};
  static constexpr int kAllBins = kColourBrightnessBins + kTextureBins;
  using Histograms = std::array<std::vector<float>, kHistogramBins.size()>;
  // A pixel's bin in each histogram, numbered across both in turn (kAllBins), as the evidence's
  // look-up table and the counts hold them.
  static std::array<int, 2> all_bins(const std::uint8_t* cue) {
    return {cue[0] * TrailCues::kLevels + cue[1],
            kColourBrightnessBins + cue[2] * TrailCues::kLevels + cue[3]};
  }

  float score(const TrailShape& s) const;
  TrailShape refine(TrailShape s, float& best) const;
  TrailShape warp(const TrailShape& s, const cv::Matx33d& h) const;
  TrailShape clamp(TrailShape s) const;
  // pheromone_scale_ and saliency_total_ of this frame's S, once per update (every fit and
  // judgement of the frame uses them).
  void summarise_saliency(const cv::Mat& saliency);
  void build_evidence(const Inputs& in, const Histograms& trail, const Histograms& background);
  TrailShape search(const std::vector<TrailShape>& seeds);
  void refine_edges();
  // Looks for a median inside the refined edges (estimate_.median_*).
  void find_median();
  void make_region(const EgoMask& vehicle);
  // predicted: the previous frame's shape moved with the camera. Returns the interior's pixels.
  int measure_cues(const cv::Mat& cues, const cv::Mat& saliency, const TrailShape& predicted);
  // The normalised histograms of the cues under two disjoint masks (CV_8U; a pixel under both
  // counts as inside only); returns the pixel counts, inside's first.
  static std::array<int, 2> count(const cv::Mat& cues, const cv::Mat& inside_mask,
                                  Histograms& inside, const cv::Mat& outside_mask,
                                  Histograms& outside);
  static void normalise(Histograms& h);
  // The layout prior's trail sample: centred at centre * the map's width, with a half-width of
  // bottom_half_width * the width at the bottom row; margin: the presence log-odds by which its
  // fit must beat the cold start's earlier ones to be kept.
  struct LayoutSample {
    float centre, bottom_half_width, margin;
  };
  static constexpr float kLayoutHalfWidth = 0.25f;
  // This frame's first histograms without a learned appearance (trail.cold_start).
  void cold_start(const Inputs& in, const LayoutSample& sample);
  // Fits the shape to the frame's own appearance: first from cold_start's histograms, then once
  // more from the interior and surroundings of the shape that these find.
  void fit_own_appearance(const Inputs& in, const LayoutSample& sample);
  // Refines the edges of estimate_.shape, fills the region, measures the cues; returns the
  // presence log-odds this frame would carry, before they are clipped (so that two fits whose
  // odds both reach the clip can still be told apart).
  float judge(const Inputs& in, const TrailShape& predicted);
  // Keep and restore one fit (estimate, tracked shapes, region, evidence), to compare several.
  void keep_fit();
  void restore_fit();
  void surroundings(const EgoMask& vehicle);

  TrailConfig params_;
  int w_, h_;
  bool learned_ = false;
  Histograms trail_, background_;              // learned (each normalised)
  Histograms frame_trail_, frame_background_;  // scratch: one frame's
  std::vector<TrailShape> tracked_;            // best shapes of the previous frame
  std::vector<TrailShape> warped_;             // the same, moved to this frame
  std::vector<TrailShape> grid_;               // the coarse re-search grid
  std::vector<TrailShape> candidates_;
  std::vector<LayoutSample> samples_;  // the cold start's, in the order tried (fixed)
  std::vector<std::pair<float, int>> ranked_;
  float pheromone_scale_ = 0;  // E's weight of S: trail.pheromone_weight / max S (0 without S)
  double saliency_total_ = 0;  // the sum of S
  float presence_log_odds_ = 0;
  int absent_frames_ = 0;  // frames in a row without a trail
  // Frames in a row with a trail present at trail.confirm_presence or above.
  int confirming_frames_ = 0;
  bool has_previous_ = false;
  TrailShape previous_shape_;
  TrailEstimate estimate_;
  struct Fit {
    TrailEstimate estimate;
    std::vector<TrailShape> tracked;
    cv::Mat region, evidence;
  } kept_fit_;
  cv::Mat evidence_, region_, outside_, scratch_;
  AlignedVector<float> prefix_;
  std::vector<float> lut_, initial_, dp_value_;
  std::vector<int> dp_choice_;
};

}  // namespace trailswarm
