#include "pipeline/field.hpp"

#include <algorithm>
#include <cmath>

#include "core/map.hpp"
#include "kernels/field_kernels.hpp"
#include "kernels/map_kernels.hpp"

namespace trailswarm {

NeuralField::NeuralField(const Config& config, int map_width, int map_height)
    : params_(config.field),
      excitation_taps_(kernels::gaussian_taps(params_.sigma_excitation * map_width)),
      inhibition_taps_(kernels::gaussian_taps(params_.sigma_inhibition * map_width)),
      input_taps_(params_.input_blur > 0 ? kernels::gaussian_taps(params_.input_blur * map_width)
                                         : std::vector<float>{}),
      scratch_(map_width, map_height,
               static_cast<int>(std::max({excitation_taps_.size(), inhibition_taps_.size(),
                                          input_taps_.size()}) /
                                2)) {
  source_x_.resize(map_width);
  source_y_.resize(map_width);
  for (cv::Mat* m : {&u_, &warped_, &f_, &excitation_, &inhibition_, &input_})
    m->create(map_height, map_width, CV_32F);
  reset();
}

void NeuralField::reset() {
  u_.setTo(0);
}

void NeuralField::warp(const cv::Matx33d& h) {
  if (h == cv::Matx33d::eye()) return;
  // Bilinear resampling of U at H^-1 (x, y); samples outside the map read 0. Written out (not
  // cv::warpPerspective) so the hot path allocates nothing and uses full float weights.
  const cv::Matx33d inv = h.inv();
  const int w = u_.cols;
  for (int y = 0; y < u_.rows; ++y) {
    kernels::project_row(inv, y, w, source_x_.data(), source_y_.data());
    kernels::warp_bilinear_row(view(u_), source_x_.data(), source_y_.data(), w,
                               warped_.ptr<float>(y));
  }
  cv::swap(u_, warped_);
}

void NeuralField::update(const cv::Mat& saliency, float evidence) {
  const cv::Mat* input = &saliency;
  if (!input_taps_.empty()) {
    kernels::separable_convolve(view(saliency), input_taps_, scratch_, span(input_));
    input = &input_;
  }
  if (params_.input == FieldInput::kMaxNormalised) {
    double peak = 0;
    cv::minMaxLoc(*input, nullptr, &peak);
    kernels::scale(view(*input), peak > 0 ? static_cast<float>(evidence / peak) : 0.0f,
                   span(input_));
    input = &input_;
  }
  const cv::Mat& s = *input;
  const kernels::EulerCoefficients k{params_.dt_over_tau,     params_.coupling,
                                     params_.gain_excitation, params_.gain_inhibition,
                                     params_.input_gain,      params_.resting_level};
  for (int step = 0; step < params_.steps; ++step) {
    kernels::clamp01(view(u_), span(f_));
    const kernels::NonzeroBox nonzero = kernels::nonzero_box(view(f_));
    kernels::separable_convolve(view(f_), nonzero, excitation_taps_, scratch_, span(excitation_));
    kernels::separable_convolve(view(f_), nonzero, inhibition_taps_, scratch_, span(inhibition_));
    kernels::euler_step(span(u_), view(excitation_), view(inhibition_), view(s), k);
  }
}

void NeuralField::activation(cv::Mat& f) const {
  f.create(u_.size(), CV_32F);
  kernels::clamp01(view(u_), span(f));
}

}  // namespace trailswarm
