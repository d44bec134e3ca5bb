// Stage E: the motion-compensated dynamic neural field (Amari 1977; spec section 5).
// tau dU/dt = -U + k (w * f(U)) + g S + h_rest, w a difference of Gaussians, f = clamp to [0,1].
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/config.hpp"
#include "kernels/field_kernels.hpp"

namespace trailswarm {

class NeuralField {
 public:
  NeuralField(const Config& config, int map_width, int map_height);

  void reset();
  // U <- U warped by h (previous -> current frame, map pixels); cells from outside become 0.
  // The identity is an exact copy.
  void warp(const cv::Matx33d& h);
  // K Euler steps driven by input_scale times the saliency map (CV_32F, map size).
  void update(const cv::Mat& saliency, float input_scale = 1.0f);
  // F = f(U), CV_32F map size.
  void activation(cv::Mat& f) const;
  const cv::Mat& potential() const { return u_; }

 private:
  FieldConfig params_;
  std::vector<float> excitation_taps_, inhibition_taps_;
  kernels::ConvolutionScratch scratch_;
  cv::Mat u_, warped_, f_, excitation_, inhibition_, input_;
  std::vector<double> source_x_, source_y_;  // warp(): one row's source coordinates
};

}  // namespace trailswarm
