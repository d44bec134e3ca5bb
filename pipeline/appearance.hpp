// Stages B and G: the trail's appearance model (paper section 4, spec section 6). A Hue x
// Saturation histogram h_ref learned online from the region of highest field activity, and its
// back-projection B_t, which raises the pheromone p-ants deposit on trail-coloured pixels.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>

namespace trailswarm {

class AppearanceModel {
 public:
  static constexpr int kHueBins = 12, kSaturationBins = 8;  // [paper 4.1]; Value is ignored
  static constexpr int kBins = kHueBins * kSaturationBins;
  using Histogram = std::array<float, kBins>;

  explicit AppearanceModel(const Config& config);

  void reset();
  bool empty() const { return reference_max_ <= 0; }
  const Histogram& reference() const { return reference_; }

  // Stage B. bgr: CV_8UC3 at map size; out: CV_32F at map size, each pixel's bin of h_ref
  // scaled so the largest bin is 1. All zero while h_ref is empty.
  void backproject(const cv::Mat& bgr, cv::Mat& out);
  // The same from precomputed bin indices (bin_indices of the map-size frame).
  void backproject_bins(const cv::Mat& bins, cv::Mat& out) const;

  // Stage G, h_ref update (Eq. 5 as the text intends, or as printed): h is the normalised
  // histogram of the processing-frame pixels under the blob mask (map size, scaled up).
  // Call only when the learning gate is open.
  void learn(const cv::Mat& bgr_processing, const cv::Mat& blob_mask_map, float max_field);
  // The ratio variant's update, at the same rate: h_T from the map pixels' bins (bin_indices)
  // under trail, h_B under background (CV_8U masks at map size). Either may be empty.
  void learn_ratio(const cv::Mat& map_bins, const cv::Mat& trail, const cv::Mat& background,
                   float max_field);
  const Histogram& background() const { return background_; }

  // The histogram bin (0..kBins-1) of each pixel of a BGR image: of its hue and saturation as
  // cv::cvtColor(COLOR_BGR2HSV) computes them for 8-bit images (H in [0,180], S in [0,255]).
  static void bin_indices(const cv::Mat& bgr, cv::Mat& bins);

 private:
  // h <- (1 - Theta) h + Theta share (or the printed weights) of the bins' counts.
  void blend(Histogram& h, const std::array<int, kBins>& counts, float max_field) const;
  void update_lookup();

  float kappa_;
  ReferenceUpdate update_;
  Backprojection backprojection_;
  Histogram reference_{}, background_{};  // background_: h_B of the ratio variant
  float reference_max_ = 0;
  std::array<float, 256> lookup_{};  // reference / max, indexed by bin
  cv::Mat map_bins_;                 // scratch
  std::vector<int> column_start_;    // learn(): first processing column of each map column
};

// The learning gate (paper 4.2): a blob exists and its centroid column lies within
// gate_width * w of the map's centre column.
bool learning_gate(bool found, double centroid_x, int map_width, float gate_width);

// How much the pheromone lies on trail colours, in [0, 1]: the saliency-weighted mean of the
// back-projection against its mean over the frame, as a share of what is left above that mean.
// 1 when the saliency lies on the most trail-coloured pixels only, 0 when it is no more
// trail-coloured than the frame (a view without the trail it learned, one colour everywhere).
// Both maps are zero on the ego vehicle; its pixels take no part in the frame's mean, which is
// over the free_pixels others.
float trail_evidence(const cv::Mat& saliency, const cv::Mat& backprojection, int free_pixels);

// The field input's weight for a frame's trail evidence (field.evidence: appearance): 0 at and
// below floor, 1 at and above full, linear between.
float evidence_weight(float evidence, float floor, float full);

// The ratio variant's learning masks from the trail region (CV_8U, map size): core = the region
// eroded by margin pixels (a square), outside = the complement of the region dilated by margin.
// scratch: any CV_8U Mat, reused.
void region_margins(const cv::Mat& region, int margin, cv::Mat& core, cv::Mat& outside,
                    cv::Mat& scratch);

}  // namespace trailswarm
