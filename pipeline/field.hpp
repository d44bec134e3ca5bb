// Stage E: the motion-compensated dynamic neural field (Amari 1977; spec section 5).
// tau dU/dt = -U + k (w * f(U)) + g S + h_rest, w a difference of Gaussians, f = clamp to [0,1].
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include <trailswarm/config.hpp>

#include "kernels/field_kernels.hpp"

namespace trailswarm {

class NeuralField {
 public:
  NeuralField(const Config& config, int map_width, int map_height);

  void reset();
  // U <- U warped by h (previous -> current frame, map pixels); cells from outside become 0.
  // The identity is an exact copy.
  void warp(const cv::Matx33d& h);
  // K Euler steps driven by the saliency map S (CV_32F, map size), blurred first when
  // field.input_blur > 0: by g S, or with field.input max-normalised by g e S / max S, where
  // evidence e in [0, 1] says how much the frame supports a trail (0 on a featureless frame:
  // deposits that carry no evidence must not be amplified into a blob).
  void update(const cv::Mat& saliency, float evidence = 1);
  // F = f(U), CV_32F map size.
  void activation(cv::Mat& f) const;
  const cv::Mat& potential() const { return u_; }

 private:
  FieldConfig params_;
  std::vector<float> excitation_taps_, inhibition_taps_, input_taps_;
  kernels::ConvolutionScratch scratch_;
  cv::Mat u_, warped_, f_, excitation_, inhibition_, input_;
  std::vector<double> source_x_, source_y_;  // warp(): one row's source coordinates
};

}  // namespace trailswarm
