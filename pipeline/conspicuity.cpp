#include "pipeline/conspicuity.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "core/map.hpp"
#include "kernels/map_kernels.hpp"

namespace trailswarm {

ConspicuityStage::ConspicuityStage(const Config& config)
    : params_(config.conspicuity), map_size_(config.frame.map_width, config.frame.map_height) {
  int deepest = 0;
  for (int c : params_.centre_levels)
    for (int d : params_.surround_deltas) deepest = std::max(deepest, c + d);
  levels_ = deepest + 1;
  cv::Size size(config.frame.processing_width, config.frame.processing_height);
  for (auto* pyramid : {&intensity_, &red_green_, &blue_yellow_}) {
    pyramid->resize(levels_);
    cv::Size s = size;
    for (int l = 0; l < levels_; ++l) {
      (*pyramid)[l].create(s, CV_32F);
      s = cv::Size((s.width + 1) / 2, (s.height + 1) / 2);
    }
  }
  upsampled_.resize(levels_);
  difference_.resize(levels_);
  for (int c : params_.centre_levels) {
    upsampled_[c].create(intensity_[c].size(), CV_32F);
    difference_[c].create(intensity_[c].size(), CV_32F);
  }
  at_map_size_.create(map_size_, CV_32F);
}

void ConspicuityStage::compute(const cv::Mat& bgr, cv::Mat& intensity, cv::Mat& colour) {
  CV_Assert(bgr.type() == CV_8UC3 && bgr.size() == intensity_[0].size());
  // Itti's colour floor: chromatic channels only where I > 0.1 max(I).
  int brightest = 0;
  for (int y = 0; y < bgr.rows; ++y)
    brightest = std::max(brightest, kernels::max_channel_sum(bgr.ptr<std::uint8_t>(y), bgr.cols));
  const float colour_floor = 0.1f * (static_cast<float>(brightest) / 3.0f / 255.0f);
  for (int y = 0; y < bgr.rows; ++y)
    kernels::itti_channels(bgr.ptr<std::uint8_t>(y), bgr.cols, colour_floor,
                           intensity_[0].ptr<float>(y), red_green_[0].ptr<float>(y),
                           blue_yellow_[0].ptr<float>(y));
  for (auto* pyramid : {&intensity_, &red_green_, &blue_yellow_})
    for (int l = 1; l < levels_; ++l)
      cv::pyrDown((*pyramid)[l - 1], (*pyramid)[l], (*pyramid)[l].size());

  intensity.create(map_size_, CV_32F);
  colour.create(map_size_, CV_32F);
  intensity.setTo(0);
  colour.setTo(0);
  // I(c,s) = |I(c) - I(s)|; RG(c,s) = |(R-G)(c) - (G-R)(s)| = |RG(c) + RG(s)|, same for BY.
  // Itti's opponent form responds to strongly coloured regions rather than colour contrast;
  // the contrast variant uses |RG(c) - RG(s)|.
  const float opponent_sign = params_.opponency == Opponency::kItti ? +1.0f : -1.0f;
  centre_surround_sum(intensity_, -1.0f, intensity);
  centre_surround_sum(red_green_, opponent_sign, colour);
  centre_surround_sum(blue_yellow_, opponent_sign, colour);
  kernels::minmax_normalise(span(intensity));
  kernels::minmax_normalise(span(colour));
}

void ConspicuityStage::centre_surround_sum(const std::vector<cv::Mat>& pyramid, float sign,
                                           cv::Mat& out) {
  for (int c : params_.centre_levels) {
    for (int delta : params_.surround_deltas) {
      const int s = c + delta;
      cv::resize(pyramid[s], upsampled_[c], pyramid[c].size(), 0, 0, cv::INTER_LINEAR);
      cv::Mat& diff = difference_[c];
      for (int y = 0; y < diff.rows; ++y)
        kernels::centre_surround(pyramid[c].ptr<float>(y), upsampled_[c].ptr<float>(y), sign,
                                 diff.ptr<float>(y), diff.cols);
      kernels::minmax_normalise(span(diff));
      const float weight = params_.normalisation == Normalisation::kItti
                               ? kernels::itti_weight(view(diff), params_.local_max_threshold)
                               : 1.0f;
      const int interpolation = diff.cols > map_size_.width ? cv::INTER_AREA : cv::INTER_LINEAR;
      cv::resize(diff, at_map_size_, map_size_, 0, 0, interpolation);
      kernels::accumulate_scaled(view(at_map_size_), weight, span(out));
    }
  }
}

}  // namespace trailswarm
