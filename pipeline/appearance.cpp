#include "pipeline/appearance.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "kernels/map_kernels.hpp"
#include "pipeline/blob.hpp"

namespace trailswarm {

AppearanceModel::AppearanceModel(const Config& config)
    : kappa_(config.appearance.kappa), update_(config.appearance.update) {}

void AppearanceModel::reset() {
  reference_.fill(0);
  reference_max_ = 0;
  lookup_.fill(0);
}

void AppearanceModel::bin_indices(const cv::Mat& bgr, cv::Mat& hsv, cv::Mat& bins) {
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);  // 8-bit: H in [0,180), S in [0,256)
  bins.create(bgr.size(), CV_8U);
  for (int y = 0; y < hsv.rows; ++y) {
    const std::uint8_t* p = hsv.ptr<std::uint8_t>(y);
    std::uint8_t* b = bins.ptr<std::uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      const int hue = std::min(kHueBins - 1, p[3 * x] * kHueBins / 180);
      const int saturation = p[3 * x + 1] * kSaturationBins / 256;
      b[x] = static_cast<std::uint8_t>(hue * kSaturationBins + saturation);
    }
  }
}

void AppearanceModel::backproject(const cv::Mat& bgr, cv::Mat& out) {
  bin_indices(bgr, map_hsv_, map_bins_);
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
  bin_indices(bgr_processing, hsv_, bins_);
  scale_mask_nearest(blob_mask_map, mask_up_, bgr_processing.size());
  std::array<double, kBins> counts{};
  double total = 0;
  for (int y = 0; y < bins_.rows; ++y) {
    const std::uint8_t* b = bins_.ptr<std::uint8_t>(y);
    const std::uint8_t* m = mask_up_.ptr<std::uint8_t>(y);
    for (int x = 0; x < bins_.cols; ++x)
      if (m[x]) {
        counts[b[x]] += 1;
        total += 1;
      }
  }
  if (total == 0) return;
  const float theta = kappa_ * max_field;
  // The text: the model moves faster when the field is more confident. Printed Eq. 5 swaps the
  // weights; kept as a variant.
  const float keep = update_ == ReferenceUpdate::kText ? 1 - theta : theta;
  reference_max_ = 0;
  for (int i = 0; i < kBins; ++i) {
    const float h = static_cast<float>(counts[i] / total);
    reference_[i] = keep * reference_[i] + (1 - keep) * h;
    reference_max_ = std::max(reference_max_, reference_[i]);
  }
  for (int i = 0; i < kBins; ++i)
    lookup_[i] = reference_max_ > 0 ? reference_[i] / reference_max_ : 0.0f;
}

bool learning_gate(bool found, double centroid_x, int map_width, float gate_width) {
  const double centre = (map_width - 1) / 2.0;
  return found && std::fabs(centroid_x - centre) <= gate_width * map_width;
}

}  // namespace trailswarm
