#include "pipeline/appearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "kernels/map_kernels.hpp"

namespace trailswarm {

AppearanceModel::AppearanceModel(const Config& config)
    : kappa_(config.appearance.kappa),
      update_(config.appearance.update),
      backprojection_(config.appearance.backprojection) {}

void AppearanceModel::reset() {
  reference_.fill(0);
  background_.fill(0);
  reference_max_ = 0;
  lookup_.fill(0);
}

namespace {

// out = the min (erode) or max (dilate) of mask over a (2 r + 1)^2 square, clipped to the map;
// separable: rows into scratch, then columns.
void square_filter(const cv::Mat& mask, int r, bool erode, cv::Mat& out, cv::Mat& scratch) {
  const int w = mask.cols, h = mask.rows;
  scratch.create(mask.size(), CV_8U);
  out.create(mask.size(), CV_8U);
  auto pick = [erode](std::uint8_t a, std::uint8_t b) {
    return erode ? std::min(a, b) : std::max(a, b);
  };
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* in = mask.ptr<std::uint8_t>(y);
    std::uint8_t* row = scratch.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      std::uint8_t v = in[x];
      for (int i = std::max(0, x - r); i <= std::min(w - 1, x + r); ++i) v = pick(v, in[i]);
      row[x] = v;
    }
  }
  for (int y = 0; y < h; ++y) {
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      std::uint8_t v = scratch.at<std::uint8_t>(y, x);
      for (int j = std::max(0, y - r); j <= std::min(h - 1, y + r); ++j)
        v = pick(v, scratch.at<std::uint8_t>(j, x));
      o[x] = v;
    }
  }
}

}  // namespace

// cvtColor plus a pass over its output allocated (cv::Mat and parallel_for_ bodies); this is
// the same integer arithmetic per pixel, straight to the bin.
void AppearanceModel::bin_indices(const cv::Mat& bgr, cv::Mat& bins) {
  bins.create(bgr.size(), CV_8U);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = bins.ptr<std::uint8_t>(y);
    kernels::hsv_bin_row(p, bgr.cols, kHueBins, kSaturationBins, out);
  }
}

void AppearanceModel::backproject(const cv::Mat& bgr, cv::Mat& out) {
  bin_indices(bgr, map_bins_);
  backproject_bins(map_bins_, out);
}

void AppearanceModel::backproject_bins(const cv::Mat& bins, cv::Mat& out) const {
  out.create(bins.size(), CV_32F);
  if (empty()) {  // (std::fill, not setTo: setTo allocates)
    for (int y = 0; y < out.rows; ++y) std::fill_n(out.ptr<float>(y), out.cols, 0.0f);
    return;
  }
  for (int y = 0; y < out.rows; ++y)
    kernels::lookup(bins.ptr<std::uint8_t>(y), lookup_.data(), out.ptr<float>(y), out.cols);
}

void AppearanceModel::learn(const cv::Mat& bgr_processing, const cv::Mat& blob_mask_map,
                            float max_field) {
  // Processing pixel (x, y) lies under map pixel (x w / W, y h / H), rounded down, as in
  // scale_mask_nearest; so map column c covers processing columns [ceil(c W / w),
  // ceil((c + 1) W / w)). Only the pixels under the blob are converted to HSV.
  const int w = blob_mask_map.cols, h = blob_mask_map.rows;
  const int width = bgr_processing.cols, height = bgr_processing.rows;
  column_start_.resize(w + 1);
  for (int c = 0; c <= w; ++c)
    column_start_[c] = static_cast<int>((static_cast<std::int64_t>(c) * width + w - 1) / w);
  std::array<int, kBins> counts{};
  int total = 0;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* m = blob_mask_map.ptr<std::uint8_t>(
        static_cast<int>(static_cast<std::int64_t>(y) * h / height));
    const std::uint8_t* p = bgr_processing.ptr<std::uint8_t>(y);
    for (int c = 0; c < w; ++c) {
      if (!m[c]) continue;
      for (int x = column_start_[c]; x < column_start_[c + 1]; ++x)
        ++counts[kernels::hsv_bin(p + 3 * x, kHueBins, kSaturationBins)];
      total += column_start_[c + 1] - column_start_[c];
    }
  }
  if (total == 0) return;
  blend(reference_, counts, max_field);
  update_lookup();
}

void AppearanceModel::learn_ratio(const cv::Mat& map_bins, const cv::Mat& trail,
                                  const cv::Mat& background, float max_field) {
  std::array<int, kBins> trail_counts{}, background_counts{};
  for (int y = 0; y < map_bins.rows; ++y) {
    const std::uint8_t* bins = map_bins.ptr<std::uint8_t>(y);
    const std::uint8_t *t = trail.ptr<std::uint8_t>(y), *b = background.ptr<std::uint8_t>(y);
    for (int x = 0; x < map_bins.cols; ++x) {
      trail_counts[bins[x]] += t[x] != 0;
      background_counts[bins[x]] += b[x] != 0;
    }
  }
  blend(reference_, trail_counts, max_field);
  blend(background_, background_counts, max_field);
  update_lookup();
}

void AppearanceModel::blend(Histogram& h, const std::array<int, kBins>& counts,
                            float max_field) const {
  long long total = 0;
  for (int c : counts) total += c;
  if (total == 0) return;
  const float theta = kappa_ * max_field;
  // The text: the model moves faster when the field is more confident. Printed Eq. 5 swaps the
  // weights; kept as a variant.
  const float keep = update_ == ReferenceUpdate::kText ? 1 - theta : theta;
  for (int i = 0; i < kBins; ++i) {
    const float share = static_cast<float>(static_cast<double>(counts[i]) / total);
    h[i] = keep * h[i] + (1 - keep) * share;
  }
}

void AppearanceModel::update_lookup() {
  reference_max_ = *std::max_element(reference_.begin(), reference_.end());
  for (int i = 0; i < kBins; ++i) {
    if (backprojection_ == Backprojection::kRatio) {
      const float both = reference_[i] + background_[i];
      lookup_[i] = both > 0 ? reference_[i] / both : 0.0f;
    } else {
      lookup_[i] = reference_max_ > 0 ? reference_[i] / reference_max_ : 0.0f;
    }
  }
}

bool learning_gate(bool found, double centroid_x, int map_width, float gate_width) {
  const double centre = (map_width - 1) / 2.0;
  return found && std::fabs(centroid_x - centre) <= gate_width * map_width;
}

float trail_evidence(const cv::Mat& saliency, const cv::Mat& backprojection, int free_pixels) {
  const double marked = cv::sum(saliency)[0];
  if (marked <= 0 || free_pixels <= 0) return 0;
  const double on_marked = saliency.dot(backprojection) / marked;
  const double overall = cv::sum(backprojection)[0] * (1.0 / free_pixels);
  return overall < 1
             ? static_cast<float>(std::clamp((on_marked - overall) / (1 - overall), 0.0, 1.0))
             : 0.0f;
}

float evidence_weight(float evidence, float floor, float full) {
  return std::clamp((evidence - floor) / std::max(full - floor, 1e-6f), 0.0f, 1.0f);
}

void region_margins(const cv::Mat& region, int margin, cv::Mat& core, cv::Mat& outside,
                    cv::Mat& scratch) {
  square_filter(region, margin, true, core, scratch);
  square_filter(region, margin, false, outside, scratch);
  for (int y = 0; y < outside.rows; ++y) {
    std::uint8_t* o = outside.ptr<std::uint8_t>(y);
    for (int x = 0; x < outside.cols; ++x) o[x] = o[x] ? 0 : 255;
  }
}

}  // namespace trailswarm
