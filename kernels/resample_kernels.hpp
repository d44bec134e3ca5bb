// Resampling kernels: the Gaussian pyramid step and separable area / bilinear resizing of float
// planes and 8-bit interleaved images, in place of cv::pyrDown and cv::resize (which allocate on
// every call). The kernels allocate nothing; a Resampling (the tap tables for one pair of sizes)
// is built once and kept by its stage.
#pragma once

#include <cstdint>
#include <vector>

#include "core/map.hpp"

namespace trailswarm::kernels {

// Reflect-101 border index (OpenCV's BORDER_REFLECT_101: ... 2 1 | 0 1 2 ... n-1 | n-2 ...).
int reflect101(int i, int n);

// dst = [1 4 6 4 1]/16 in x and y, sampled at the even source pixels, reflect-101 borders
// (cv::pyrDown). dst: ((w+1)/2) x ((h+1)/2); scratch: src.height rows of dst.width.
void pyr_down(MapView src, MapSpan scratch, MapSpan dst);

// One axis of a separable resampling, tap-major: out[i] = sum over k < taps of
// weight[k * out_size + i] * in[index[k * out_size + i]]; unused taps have weight 0.
struct ResampleAxis {
  int in_size = 0, out_size = 0, taps = 0;
  std::vector<std::int32_t> index;
  std::vector<float> weight;
};

// Area averaging where an axis shrinks (cv::INTER_AREA's weights, any factor), bilinear between
// pixel centres where it grows (cv::INTER_LINEAR, edge pixels repeated), the identity where equal.
struct Resampling {
  ResampleAxis x, y;  // x counts interleaved elements (pixels * channels)
};
Resampling make_resampling(int in_width, int in_height, int out_width, int out_height,
                           int channels);

// out = the resampling of in (widths in elements); row_scratch: in.width floats.
void resample(MapView in, const Resampling& r, float* row_scratch, MapSpan out);
// The same for 8-bit images, rounded to nearest (halves up) and saturated.
void resample(PlaneView<const std::uint8_t> in, const Resampling& r, float* row_scratch,
              PlaneView<std::uint8_t> out);

}  // namespace trailswarm::kernels
