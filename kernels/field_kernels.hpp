// Kernels of the dynamic neural field (spec section 5): Gaussian taps, a separable convolution
// with zero padding (cells outside the map have no activity) and the explicit Euler step.
#pragma once

#include <vector>

#include <opencv2/core/matx.hpp>

#include "core/aligned.hpp"
#include "core/map.hpp"

namespace trailswarm::kernels {

// Normalised Gaussian taps (sum 1), radius ceil(3 sigma).
std::vector<float> gaussian_taps(float sigma);

// Working memory of separable_convolve for maps up to width x height and taps up to max_radius:
// a zero-padded copy of one input row, and the row pass's output between zero rows, so that
// every output pixel runs the same vector code (zero padding by data, not by branches).
struct ConvolutionScratch {
  ConvolutionScratch(int width, int height, int max_radius);
  int width, height, max_radius;
  AlignedVector<float> row, rows;
};

// out = taps (x) taps * in with symmetric, non-negative taps, zero outside the map. Only the
// box of non-zero inputs grown by the radius is computed (elsewhere every output is +0, as the
// full sums give): the same results, faster on sparse maps such as the field's F. Throws
// std::invalid_argument if the scratch is too small or a tap is negative.
void separable_convolve(MapView in, const std::vector<float>& taps, ConvolutionScratch& scratch,
                        MapSpan out);

// The half-open box [x0, x1) x [y0, y1) holding every pixel of a map whose bits are not all zero
// (so -0 and NaN count); all 0 when there is none.
struct NonzeroBox {
  int x0, x1, y0, y1;
};
NonzeroBox nonzero_box(MapView in);
// The same with in's nonzero_box(in) given, for several convolutions of one map.
void separable_convolve(MapView in, const NonzeroBox& nonzero, const std::vector<float>& taps,
                        ConvolutionScratch& scratch, MapSpan out);

// The source coordinates (sx[x], sy[x]) = h (x, y) of map row y, x in [0, w), dehomogenised:
// x' = (h00 x + h01 y + h02) / (h20 x + h21 y + h22), in double, summed left to right.
void project_row(const cv::Matx33d& h, int y, int w, double* sx, double* sy);

// out[i] = src bilinearly sampled at (sx[i], sy[i]) (pixel centres at integers), 0 where the
// point is not inside (-1, w) x (-1, h); taps outside src read 0. As the plain loop: x0 =
// floor(sx), fx = float(sx - x0), top = a + fx (b - a), bottom likewise, top + fy (bottom - top).
void warp_bilinear_row(MapView src, const double* sx, const double* sy, int n, float* out);

// u += dt * (-u + coupling * (ke * excitation - ki * inhibition) + g * s + h_rest)
struct EulerCoefficients {
  float dt, coupling, gain_excitation, gain_inhibition, input_gain, resting_level;
};
void euler_step(MapSpan u, MapView excitation, MapView inhibition, MapView s,
                const EulerCoefficients& k);

}  // namespace trailswarm::kernels
