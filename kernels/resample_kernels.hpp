// Resampling kernels: the Gaussian pyramid step and separable area / bilinear resizing of float
// planes and 8-bit interleaved images, in place of cv::pyrDown and cv::resize (which allocate on
// every call). The kernels allocate nothing; a Resampling (the tap tables for one pair of sizes)
// is built once and kept by its stage.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/map.hpp"

namespace trailswarm::kernels {

// Reflect-101 border index (OpenCV's BORDER_REFLECT_101: ... 2 1 | 0 1 2 ... n-1 | n-2 ...).
int reflect101(int i, int n);

// dst = [1 4 6 4 1]/16 in y and x, sampled at the even source pixels, reflect-101 borders
// (cv::pyrDown). dst: ((w+1)/2) x ((h+1)/2); row_scratch: src.width floats.
void pyr_down(MapView src, float* row_scratch, MapSpan dst);
// One row of pyr_down: rows are the source rows 2y-2 .. 2y+2 (reflected) of width floats.
// For callers that produce the source rows on the fly instead of storing the whole level.
void pyr_down_row(const float* const rows[5], int width, float* row_scratch, float* dst,
                  int dst_width);

// One axis of a separable resampling, tap-major: out[i] = sum over k < taps of
// weight[k * out_size + i] * in[index[k * out_size + i]]; unused taps have weight 0.
struct ResampleAxis {
  int in_size = 0, out_size = 0, taps = 0;
  std::vector<std::int32_t> index;
  std::vector<float> weight;
  int channels = 1;
  // Axes of 1 or 3 channels the x pass resamples without gathers: `factor` 1 to 4 where every
  // output pixel is the mean of that many whole source pixels (an integer shrinking factor, or 1
  // for the identity), otherwise 0; `doubles` where the axis grows to twice its size.
  int factor = 0;
  bool doubles = false;
  // Other axes of 1 or 3 channels the x pass resamples a block of output pixels at a time from
  // one vector of consecutive source pixels, each tap a lane permutation of it, where every
  // output's taps lie within a vector's width: one Window per vector length (lanes 4 to 64) the
  // axis fits; a target whose length has none keeps the gathers. Pixels here, not elements.
  struct Window {
    int lanes = 0;
    std::vector<std::int32_t> first_output;  // per block, then the axis's output pixels
    std::vector<std::int32_t> first_source;  // per block: the vector's first source pixel
    std::vector<std::int32_t> offset;        // per block, tap and lane: source pixel - first
    std::vector<float> weight;               // per block, tap and lane (0 past the block)
  };
  std::vector<Window> windows;
  const Window* window(int lanes) const {
    for (const Window& w : windows)
      if (w.lanes == lanes) return &w;
    return nullptr;
  }

  // The x pass's gather-free paths deinterleave 3 channels into planes first.
  bool uses_planes() const { return (factor > 0 || doubles || !windows.empty()) && channels == 3; }
  // Floats of scratch the x pass needs besides its input row.
  std::size_t row_scratch() const {
    return uses_planes() ? static_cast<std::size_t>(in_size) + 2 * out_size : 0;
  }
};

// Area averaging where an axis shrinks (cv::INTER_AREA's weights, any factor), bilinear between
// pixel centres where it grows (cv::INTER_LINEAR, edge pixels repeated), the identity where equal.
struct Resampling {
  ResampleAxis x, y;  // x counts interleaved elements (pixels * channels)

  // Growing vertically, each source row is resampled horizontally once and the results are
  // combined; otherwise each output row combines source rows, then is resampled horizontally.
  bool horizontal_first() const { return y.out_size > y.in_size; }
  // Floats of scratch resample() needs.
  std::size_t scratch_size() const {
    return (horizontal_first() ? static_cast<std::size_t>(y.in_size) * x.out_size + x.in_size
                               : static_cast<std::size_t>(x.in_size)) +
           x.row_scratch();
  }
};
Resampling make_resampling(int in_width, int in_height, int out_width, int out_height,
                           int channels);

// out = the resampling of in (widths in elements); scratch: r.scratch_size() floats.
void resample(MapView in, const Resampling& r, float* scratch, MapSpan out);
// The same for 8-bit images, rounded to nearest (halves up) and saturated.
void resample(PlaneView<const std::uint8_t> in, const Resampling& r, float* scratch,
              PlaneView<std::uint8_t> out);

// out = output row j of the y pass of axis y over the 8-bit rows of in (in.width elements),
// as floats: out[i] = sum over taps k, in order, of weight * row(index)[i] (unused taps skipped).
void resample_rows(PlaneView<const std::uint8_t> in, const ResampleAxis& y, int j, float* out);

// out = the x pass of the one-channel axis x over the grey levels 0.114 b + 0.587 g + 0.299 r
// (cv::COLOR_BGR2GRAY's weights, summed in that order) of an interleaved BGR row of x.in_size
// pixels; grey: x.in_size floats of scratch.
void resample_grey_row(const float* bgr, const ResampleAxis& x, float* grey, float* out);

}  // namespace trailswarm::kernels
