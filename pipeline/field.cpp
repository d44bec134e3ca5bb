#include "pipeline/field.hpp"

#include <opencv2/imgproc.hpp>

#include "core/map.hpp"
#include "kernels/field_kernels.hpp"
#include "kernels/map_kernels.hpp"

namespace trailswarm {

NeuralField::NeuralField(const Config& config, int map_width, int map_height)
    : params_(config.field),
      excitation_taps_(kernels::gaussian_taps(params_.sigma_excitation * map_width)),
      inhibition_taps_(kernels::gaussian_taps(params_.sigma_inhibition * map_width)) {
  for (cv::Mat* m : {&u_, &warped_, &f_, &excitation_, &inhibition_, &scratch_})
    m->create(map_height, map_width, CV_32F);
  reset();
}

void NeuralField::reset() {
  u_.setTo(0);
}

void NeuralField::warp(const cv::Matx33d& h) {
  if (h == cv::Matx33d::eye()) return;
  cv::warpPerspective(u_, warped_, h, u_.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  cv::swap(u_, warped_);
}

void NeuralField::update(const cv::Mat& s) {
  const kernels::EulerCoefficients k{params_.dt_over_tau,     params_.coupling,
                                     params_.gain_excitation, params_.gain_inhibition,
                                     params_.input_gain,      params_.resting_level};
  for (int step = 0; step < params_.steps; ++step) {
    kernels::clamp01(view(u_), span(f_));
    kernels::separable_convolve(view(f_), excitation_taps_, span(scratch_), span(excitation_));
    kernels::separable_convolve(view(f_), inhibition_taps_, span(scratch_), span(inhibition_));
    kernels::euler_step(span(u_), view(excitation_), view(inhibition_), view(s), k);
  }
}

void NeuralField::activation(cv::Mat& f) const {
  f.create(u_.size(), CV_32F);
  kernels::clamp01(view(u_), span(f));
}

}  // namespace trailswarm
