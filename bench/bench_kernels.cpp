// Google Benchmark cases for each kernel in kernels/, on a grid of sizes, and the two yardsticks
// of the floors in docs/profiling.md: a memory copy (bandwidth) and chains of FMAs (peak
// arithmetic). See bench/README.md for how to run them.
//
// bytes_per_second counts what a kernel must read and write at least: each input element read
// once and each output element written once; taps, tables and scratch that stay in the cache
// are not counted, nor is a second pass over data the kernel reads twice. items_per_second
// counts output elements (pixels unless a case says otherwise). Plane sizes are map sizes
// (80x60 .. 640x480: the engine's maps are 160x120, its processing frame 640x480).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "bench/peak_fma.hpp"
#include "core/rng.hpp"
#include "kernels/field_kernels.hpp"
#include "kernels/map_kernels.hpp"
#include "kernels/philox.hpp"
#include "kernels/resample_kernels.hpp"
#include "kernels/simd.hpp"
#include "kernels/trail_kernels.hpp"
#include "kernels/walk_kernels.hpp"
#include "pipeline/appearance.hpp"
#include "pipeline/detector.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

const demo::DemoSequence& sequence() {
  static const demo::DemoSequence s(demo::DemoOptions{.frames = 30});
  return s;
}

// The demo's first frame at the size (area when shrinking, bilinear when growing).
cv::Mat bgr_at(cv::Size size) {
  const cv::Mat& frame = sequence().frame(0).bgr;
  cv::Mat resized;
  cv::resize(frame, resized, size, 0, 0,
             size.width < frame.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

// A float plane of the frame with a map's values: its Itti intensity in [0, 1].
cv::Mat plane_at(cv::Size size) {
  const cv::Mat bgr = bgr_at(size);
  cv::Mat intensity(size, CV_32F), rg(size, CV_32F), by(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    kernels::itti_channels(bgr.ptr<std::uint8_t>(y), size.width, 0.05f, intensity.ptr<float>(y),
                           rg.ptr<float>(y), by.ptr<float>(y));
  return intensity;
}

cv::Size size_of(const benchmark::State& state) {
  return {static_cast<int>(state.range(0)), static_cast<int>(state.range(1))};
}

// Bytes read and written and items made per iteration, as rates.
void set_rates(benchmark::State& state, double bytes, double items) {
  state.SetBytesProcessed(
      static_cast<std::int64_t>(bytes * static_cast<double>(state.iterations())));
  state.SetItemsProcessed(
      static_cast<std::int64_t>(items * static_cast<double>(state.iterations())));
}

void set_flops(benchmark::State& state, double flops) {
  state.counters["flops"] = benchmark::Counter(flops * static_cast<double>(state.iterations()),
                                               benchmark::Counter::kIsRate);
}

void map_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h"})->Args({80, 60})->Args({160, 120})->Args({320, 240})->Args({640, 480});
}

// ---- map_kernels ----------------------------------------------------------------------------

void BM_GreyAndSquare(benchmark::State& state) {
  const cv::Mat bgr = bgr_at(size_of(state));
  cv::Mat grey(bgr.size(), CV_32F), square(bgr.size(), CV_32F);
  for (auto _ : state)
    for (int y = 0; y < bgr.rows; ++y)
      kernels::grey_and_square(bgr.ptr<std::uint8_t>(y), bgr.cols, grey.ptr<float>(y),
                               square.ptr<float>(y));
  set_rates(state, bgr.total() * (3 + 8.0), bgr.total());
}
BENCHMARK(BM_GreyAndSquare)->Apply(map_sizes);

void BM_MaxChannelSum(benchmark::State& state) {
  const cv::Mat bgr = bgr_at(size_of(state));
  for (auto _ : state) {
    int best = 0;
    for (int y = 0; y < bgr.rows; ++y)
      best = std::max(best, kernels::max_channel_sum(bgr.ptr<std::uint8_t>(y), bgr.cols));
    benchmark::DoNotOptimize(best);
  }
  set_rates(state, bgr.total() * 3.0, bgr.total());
}
BENCHMARK(BM_MaxChannelSum)->Apply(map_sizes);

void BM_IttiChannels(benchmark::State& state) {
  const cv::Mat bgr = bgr_at(size_of(state));
  cv::Mat intensity(bgr.size(), CV_32F), rg(bgr.size(), CV_32F), by(bgr.size(), CV_32F);
  for (auto _ : state)
    for (int y = 0; y < bgr.rows; ++y)
      kernels::itti_channels(bgr.ptr<std::uint8_t>(y), bgr.cols, 0.05f, intensity.ptr<float>(y),
                             rg.ptr<float>(y), by.ptr<float>(y));
  set_rates(state, bgr.total() * (3 + 12.0), bgr.total());
}
BENCHMARK(BM_IttiChannels)->Apply(map_sizes);

// The appearance model's hue-saturation bin of every pixel (BGR bytes in, one byte out).
void BM_HsvBinRow(benchmark::State& state) {
  const cv::Mat bgr = bgr_at(size_of(state));
  cv::Mat bins(bgr.size(), CV_8U);
  for (auto _ : state)
    for (int y = 0; y < bgr.rows; ++y)
      kernels::hsv_bin_row(bgr.ptr<std::uint8_t>(y), bgr.cols, AppearanceModel::kHueBins,
                           AppearanceModel::kSaturationBins, bins.ptr<std::uint8_t>(y));
  set_rates(state, bgr.total() * (3 + 1.0), bgr.total());
}
BENCHMARK(BM_HsvBinRow)->Apply(map_sizes);

void BM_CentreSurround(benchmark::State& state) {
  const cv::Mat centre = plane_at(size_of(state));
  cv::Mat surround, out(centre.size(), CV_32F);
  cv::blur(centre, surround, {9, 9});
  for (auto _ : state) {
    float lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < centre.rows; ++y)
      kernels::centre_surround(centre.ptr<float>(y), surround.ptr<float>(y), -1.0f,
                               out.ptr<float>(y), centre.cols, lo, hi);
    benchmark::DoNotOptimize(lo + hi);
  }
  set_rates(state, centre.total() * 12.0, centre.total());
}
BENCHMARK(BM_CentreSurround)->Apply(map_sizes);

// In place: after the first iteration the map is in [0, 1] already, which costs the same.
void BM_MinmaxNormalise(benchmark::State& state) {
  cv::Mat map = plane_at(size_of(state)) * 3.0f;
  for (auto _ : state) kernels::minmax_normalise(span(map));
  set_rates(state, map.total() * 8.0, map.total());
}
BENCHMARK(BM_MinmaxNormalise)->Apply(map_sizes);

// Over the whole map (the swarm asks for the creation band, or a creation window).
void BM_RectangleMax(benchmark::State& state) {
  const cv::Mat map = plane_at(size_of(state));
  for (auto _ : state)
    benchmark::DoNotOptimize(kernels::rectangle_max(view(map), 0, map.cols - 1, 0, map.rows - 1));
  set_rates(state, map.total() * 4.0, map.total());
}
BENCHMARK(BM_RectangleMax)->Apply(map_sizes);

// One creation row's window means (the swarm tabulates one per creation row): the default
// window (swarm.window_width, window_height) scaled to the map; items are the output columns.
void BM_WindowMeans(benchmark::State& state) {
  const cv::Mat map = plane_at(size_of(state));
  const Config config;
  const int half_width = static_cast<int>(std::lround(config.swarm.window_width * map.cols / 2));
  const int height = static_cast<int>(std::lround(config.swarm.window_height * map.rows));
  const int y1 = map.rows - 1, y0 = std::max(0, y1 - height);
  std::vector<float> column_sums(map.cols), out(map.cols);
  for (auto _ : state)
    kernels::window_means(view(map), y0, y1, half_width, column_sums.data(), out.data());
  set_rates(state, 4.0 * map.cols * (y1 - y0 + 1) + 4.0 * map.cols, map.cols);
}
BENCHMARK(BM_WindowMeans)->Apply(map_sizes);

void BM_IttiWeight(benchmark::State& state) {
  cv::Mat map = plane_at(size_of(state));
  kernels::minmax_normalise(span(map));
  for (auto _ : state) benchmark::DoNotOptimize(kernels::itti_weight(view(map), 0.1f));
  set_rates(state, map.total() * 4.0, map.total());
}
BENCHMARK(BM_IttiWeight)->Apply(map_sizes);

// Shi-Tomasi's response of the interior pixels of a plane, from its Sobel derivatives (what the
// motion stage computes before its corners); returns the largest.
struct CornerResponse {
  cv::Mat dx, dy, score;
  explicit CornerResponse(const cv::Mat& grey) : score(grey.size(), CV_32F, cv::Scalar(0)) {
    cv::Sobel(grey, dx, CV_32F, 1, 0);
    cv::Sobel(grey, dy, CV_32F, 0, 1);
  }
  float compute() {
    float best = 0;
    for (int y = 1; y < score.rows - 1; ++y) {
      const float* gx[3] = {dx.ptr<float>(y - 1) + 1, dx.ptr<float>(y) + 1,
                            dx.ptr<float>(y + 1) + 1};
      const float* gy[3] = {dy.ptr<float>(y - 1) + 1, dy.ptr<float>(y) + 1,
                            dy.ptr<float>(y + 1) + 1};
      best = std::max(best,
                      kernels::min_eigenvalue_row(gx, gy, score.cols - 2, score.ptr<float>(y) + 1));
    }
    return best;
  }
};

// The response of every interior pixel (the motion stage's corners at 160x120): two planes read,
// one written.
void BM_MinEigenvalueRow(benchmark::State& state) {
  const cv::Mat grey = plane_at(size_of(state));
  CornerResponse response(grey);
  for (auto _ : state) benchmark::DoNotOptimize(response.compute());
  set_rates(state, 3.0 * 4 * grey.total(), grey.total());
}
BENCHMARK(BM_MinEigenvalueRow)->Apply(map_sizes);

// The corners' candidates: the 3x3 local maxima above 1% of the best response of a textured
// plane's interior rows (the motion stage at 160x120); three rows read a pixel, the maxima
// written.
void BM_LocalMaximaRow(benchmark::State& state) {
  const cv::Mat grey = plane_at(size_of(state));
  CornerResponse response(grey);
  const float threshold = 0.01f * response.compute();
  const cv::Mat& score = response.score;
  const int n = grey.cols - 4;
  std::vector<std::int32_t> found(n + kernels::kMaximaSlack);
  std::int64_t maxima = 0;
  for (auto _ : state)
    for (int y = 2; y < grey.rows - 2; ++y)
      maxima +=
          kernels::local_maxima_row(score.ptr<float>(y - 1) + 2, score.ptr<float>(y) + 2,
                                    score.ptr<float>(y + 1) + 2, n, threshold, false, found.data());
  benchmark::DoNotOptimize(maxima);
  state.counters["maxima_per_row"] = benchmark::Counter(
      static_cast<double>(maxima) / (grey.rows - 4), benchmark::Counter::kAvgIterations);
  set_rates(state, 3.0 * 4 * grey.total(), grey.total());
}
BENCHMARK(BM_LocalMaximaRow)->Apply(map_sizes);

// Lucas-Kanade's per-iteration sums over one 15x15 window (225 floats, padded to 240): four
// floats read a pixel, two sums.
void BM_PartialMismatchDots(benchmark::State& state) {
  const cv::Mat values = plane_at(cv::Size(240, 4));
  float x = 0, y = 0;
  for (auto _ : state) {
    kernels::partial_mismatch_dots(values.ptr<float>(0), values.ptr<float>(1), values.ptr<float>(2),
                                   values.ptr<float>(3), 240, x, y);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(y);
  }
  set_rates(state, 240 * 16.0, 240);
}
BENCHMARK(BM_PartialMismatchDots);

void BM_AccumulateScaled(benchmark::State& state) {
  const cv::Mat src = plane_at(size_of(state));
  cv::Mat dst = cv::Mat::zeros(src.size(), CV_32F);
  for (auto _ : state) kernels::accumulate_scaled(view(src), 1e-3f, span(dst));
  set_rates(state, src.total() * 12.0, src.total());
}
BENCHMARK(BM_AccumulateScaled)->Apply(map_sizes);

void BM_Clamp01(benchmark::State& state) {
  const cv::Mat in = plane_at(size_of(state)) * 2.0f - 0.5f;
  cv::Mat out(in.size(), CV_32F);
  for (auto _ : state) kernels::clamp01(view(in), span(out));
  set_rates(state, in.total() * 8.0, in.total());
}
BENCHMARK(BM_Clamp01)->Apply(map_sizes);

void BM_Scale(benchmark::State& state) {
  const cv::Mat in = plane_at(size_of(state));
  cv::Mat out(in.size(), CV_32F);
  for (auto _ : state) kernels::scale(view(in), 0.5f, span(out));
  set_rates(state, in.total() * 8.0, in.total());
}
BENCHMARK(BM_Scale)->Apply(map_sizes);

void BM_Average(benchmark::State& state) {
  const cv::Mat a = plane_at(size_of(state));
  const cv::Mat b = 1.0f - a;
  cv::Mat out(a.size(), CV_32F);
  for (auto _ : state) kernels::average(view(a), view(b), span(out));
  set_rates(state, a.total() * 12.0, a.total());
}
BENCHMARK(BM_Average)->Apply(map_sizes);

// The back-projection's table look-up (stage B): a byte index per pixel, a float out.
void BM_Lookup(benchmark::State& state) {
  const cv::Size size = size_of(state);
  cv::Mat index(size, CV_8U);
  cv::randu(index, 0, 256);
  std::vector<float> table(256);
  for (int i = 0; i < 256; ++i) table[i] = static_cast<float>(i) / 255.0f;
  cv::Mat out(size, CV_32F);
  for (auto _ : state)
    for (int y = 0; y < size.height; ++y)
      kernels::lookup(index.ptr<std::uint8_t>(y), table.data(), out.ptr<float>(y), size.width);
  set_rates(state, index.total() * (1 + 4.0), index.total());
}
BENCHMARK(BM_Lookup)->Apply(map_sizes);

// ---- field_kernels --------------------------------------------------------------------------

// The field's two lateral kernels at the default sigmas scaled to the map width, on a dense map
// and on one that is zero but for a centred blob of a twentieth of it (the field's F is about
// that; the kernel computes only around the non-zero box). flops counts the operations the
// symmetric sum does on the whole map: per pixel and pass, a multiply and three operations per
// pair of taps around the centre (3 radius + 1).
template <float FieldConfig::*kSigma, bool kSparse>
void BM_SeparableConvolve(benchmark::State& state) {
  const cv::Mat dense = plane_at(size_of(state));
  cv::Mat in = dense;
  if (kSparse) {
    const cv::Rect blob((dense.cols * 7) / 18, (dense.rows * 7) / 18, (dense.cols * 2) / 9,
                        (dense.rows * 2) / 9);
    in = cv::Mat(dense.size(), CV_32F, cv::Scalar(0));  // (not into dense's buffer)
    dense(blob).copyTo(in(blob));
  }
  const std::vector<float> taps =
      kernels::gaussian_taps(Config{}.field.*kSigma * static_cast<float>(in.cols));
  const int radius = static_cast<int>(taps.size() / 2);
  kernels::ConvolutionScratch scratch(in.cols, in.rows, radius);
  cv::Mat out(in.size(), CV_32F);
  for (auto _ : state) kernels::separable_convolve(view(in), taps, scratch, span(out));
  set_rates(state, in.total() * 8.0, in.total());
  set_flops(state, in.total() * 2.0 * (3 * radius + 1));
  state.counters["taps"] = static_cast<double>(taps.size());
}
BENCHMARK(BM_SeparableConvolve<&FieldConfig::sigma_excitation, false>)
    ->Name("BM_SeparableConvolve/excitation")
    ->Apply(map_sizes);
BENCHMARK(BM_SeparableConvolve<&FieldConfig::sigma_inhibition, false>)
    ->Name("BM_SeparableConvolve/inhibition")
    ->Apply(map_sizes);
BENCHMARK(BM_SeparableConvolve<&FieldConfig::sigma_excitation, true>)
    ->Name("BM_SeparableConvolve/excitation_sparse")
    ->Apply(map_sizes);
BENCHMARK(BM_SeparableConvolve<&FieldConfig::sigma_inhibition, true>)
    ->Name("BM_SeparableConvolve/inhibition_sparse")
    ->Apply(map_sizes);

// Every row of the map through a homography like a frame's ego-motion; the source coordinates
// are doubles (16 bytes a pixel written).
void BM_ProjectRow(benchmark::State& state) {
  const cv::Size size = size_of(state);
  const cv::Matx33d h(1.01, 0.002, -1.5, -0.003, 0.99, 0.8, 1e-5, 2e-5, 1.0);
  std::vector<double> sx(size.width), sy(size.width);
  for (auto _ : state) {
    for (int y = 0; y < size.height; ++y)
      kernels::project_row(h, y, size.width, sx.data(), sy.data());
    benchmark::DoNotOptimize(sx.data());
  }
  set_rates(state, 16.0 * size.area(), size.area());
}
BENCHMARK(BM_ProjectRow)->Apply(map_sizes);

// The field's warp: every row of the map projected as above, then sampled bilinearly (16 bytes
// of coordinates and four gathered floats read, one float written a pixel).
void BM_WarpBilinearRow(benchmark::State& state) {
  const cv::Size size = size_of(state);
  const cv::Mat u = plane_at(size);
  cv::Mat warped(size, CV_32F);
  const cv::Matx33d h(1.01, 0.002, -1.5, -0.003, 0.99, 0.8, 1e-5, 2e-5, 1.0);
  std::vector<double> sx(size.width), sy(size.width);
  for (auto _ : state)
    for (int y = 0; y < size.height; ++y) {
      kernels::project_row(h, y, size.width, sx.data(), sy.data());
      kernels::warp_bilinear_row(view(u), sx.data(), sy.data(), size.width, warped.ptr<float>(y));
    }
  set_rates(state, (16.0 + 16 + 4) * size.area(), size.area());
}
BENCHMARK(BM_WarpBilinearRow)->Apply(map_sizes);

// One explicit Euler step: reads u, excitation, inhibition and s, writes u (11 flops a pixel).
void BM_EulerStep(benchmark::State& state) {
  const cv::Mat s = plane_at(size_of(state));
  cv::Mat u = s * 0.5f, excitation = s * 0.8f, inhibition = s * 0.6f;
  const FieldConfig& f = Config{}.field;
  const kernels::EulerCoefficients k{f.dt_over_tau,     f.coupling,   f.gain_excitation,
                                     f.gain_inhibition, f.input_gain, f.resting_level};
  for (auto _ : state) kernels::euler_step(span(u), view(excitation), view(inhibition), view(s), k);
  set_rates(state, s.total() * 20.0, s.total());
  set_flops(state, s.total() * 11.0);
}
BENCHMARK(BM_EulerStep)->Apply(map_sizes);

// ---- resample_kernels -----------------------------------------------------------------------

// One Gaussian pyramid step (items: output pixels, a quarter of the input's).
void BM_PyrDown(benchmark::State& state) {
  const cv::Mat src = plane_at(size_of(state));
  cv::Mat dst((src.rows + 1) / 2, (src.cols + 1) / 2, CV_32F);
  std::vector<float> row(src.cols);
  for (auto _ : state) kernels::pyr_down(view(src), row.data(), span(dst));
  set_rates(state, 4.0 * (src.total() + dst.total()), dst.total());
}
BENCHMARK(BM_PyrDown)->Apply(map_sizes);

// A float plane to a quarter of its width and height by area (the trail cues' grey level to
// map size) and back up by 4 bilinearly (a surround level to its centre level).
template <bool kUp>
void BM_ResampleFloat(benchmark::State& state) {
  const cv::Size large = size_of(state), small(large.width / 4, large.height / 4);
  const cv::Size from = kUp ? small : large, to = kUp ? large : small;
  const cv::Mat in = plane_at(from);
  cv::Mat out(to, CV_32F);
  const kernels::Resampling r =
      kernels::make_resampling(from.width, from.height, to.width, to.height, 1);
  std::vector<float> scratch(r.scratch_size());
  for (auto _ : state) kernels::resample(view(in), r, scratch.data(), span(out));
  set_rates(state, 4.0 * (in.total() + out.total()), out.total());
}
BENCHMARK(BM_ResampleFloat<false>)->Name("BM_ResampleFloat/down4")->Apply(map_sizes);
BENCHMARK(BM_ResampleFloat<true>)->Name("BM_ResampleFloat/up4")->Apply(map_sizes);

// The input frame (BGR) to the 640x480 processing frame, from the inputs bench/README.md
// measures (a 640x480 input is copied, not resampled), from YCOR's stills (1024x544) and eval's
// sway views of them (576x432), whose widths are no integer multiple of 640; and the processing
// frame to map sizes (w, h: the input; items: output pixels).
void BM_ResampleBytes(benchmark::State& state) {
  const cv::Size from = size_of(state), to(state.range(2), state.range(3));
  const cv::Mat in = bgr_at(from);
  cv::Mat out(to, CV_8UC3);
  const kernels::Resampling r =
      kernels::make_resampling(from.width, from.height, to.width, to.height, 3);
  std::vector<float> scratch(r.scratch_size());
  for (auto _ : state) kernels::resample(byte_view(in), r, scratch.data(), byte_span(out));
  set_rates(state, 3.0 * (in.total() + out.total()), out.total());
}
BENCHMARK(BM_ResampleBytes)
    ->ArgNames({"w", "h", "to_w", "to_h"})
    ->Args({320, 240, 640, 480})
    ->Args({1280, 720, 640, 480})
    ->Args({1920, 1080, 640, 480})
    ->Args({1024, 544, 640, 480})
    ->Args({576, 432, 640, 480})
    ->Args({640, 480, 80, 60})
    ->Args({640, 480, 160, 120})
    ->Args({640, 480, 320, 240});

// The motion stage's grey row: the grey levels of a BGR float row (its processing rows' area
// sums), then a quarter of its width (640 to 160, as by default) or another factor (gathers).
void BM_ResampleGreyRow(benchmark::State& state) {
  const int from = static_cast<int>(state.range(0)), to = static_cast<int>(state.range(1));
  const kernels::ResampleAxis x = kernels::make_resampling(from, 1, to, 1, 1).x;
  std::vector<float> bgr(3 * static_cast<std::size_t>(from)), grey(from), out(to);
  for (std::size_t i = 0; i < bgr.size(); ++i) bgr[i] = static_cast<float>(i % 251);
  for (auto _ : state) {
    kernels::resample_grey_row(bgr.data(), x, grey.data(), out.data());
    benchmark::DoNotOptimize(out.data());
  }
  set_rates(state, 4.0 * (bgr.size() + out.size()), out.size());
}
BENCHMARK(BM_ResampleGreyRow)
    ->ArgNames({"w", "to_w"})
    ->Args({320, 80})
    ->Args({640, 160})
    ->Args({1280, 320})
    ->Args({640, 200});

// ---- trail_kernels --------------------------------------------------------------------------

// The trail model's cue bytes of every pixel: the grey means and squares (three rows of each
// read once), the BGR bytes and bins in, four bytes a pixel out.
void BM_TrailCueRow(benchmark::State& state) {
  const cv::Mat bgr = bgr_at(size_of(state));
  cv::Mat grey(bgr.size(), CV_32F), square(bgr.size(), CV_32F), bins(bgr.size(), CV_8U),
      cues(bgr.size(), CV_8UC4);
  for (int y = 0; y < bgr.rows; ++y)
    kernels::grey_and_square(bgr.ptr<std::uint8_t>(y), bgr.cols, grey.ptr<float>(y),
                             square.ptr<float>(y));
  for (int i = 0; i < static_cast<int>(bins.total()); ++i) bins.data[i] = bgr.data[3 * i] >> 2;
  const int h = bgr.rows;
  for (auto _ : state)
    for (int y = 0; y < h; ++y)
      kernels::trail_cue_row(grey.ptr<float>(y), grey.ptr<float>(std::max(0, y - 1)),
                             grey.ptr<float>(std::min(h - 1, y + 1)), square.ptr<float>(y),
                             bgr.ptr<std::uint8_t>(y), bins.ptr<std::uint8_t>(y), bgr.cols,
                             cues.ptr<std::uint8_t>(y));
  set_rates(state, bgr.total() * (4 + 4 + 3 + 1 + 4.0), bgr.total());
}
BENCHMARK(BM_TrailCueRow)->Apply(map_sizes);

// The trail model's shape score over the prefix rows of a map of both signs, for a shape like the
// re-search grid's middle one (a third of the width at the bottom, its apex half way up): items
// are the rows summed, bytes the four prefix entries each row reads.
void BM_ShapeSum(benchmark::State& state) {
  const cv::Size size = size_of(state);
  const cv::Mat evidence = plane_at(size) * 2.0f - 1.0f;  // values of both signs
  std::vector<float> prefix(static_cast<std::size_t>(size.width + 1) * size.height);
  kernels::row_prefix_sums(view(evidence), prefix.data());
  const float w = static_cast<float>(size.width), h = static_cast<float>(size.height);
  const kernels::TrailShape shape{0.5f * w, 0.15f * w, 0.5f * w, 0.5f * h, 0.015f * w, 0.0f};
  const int top = size.height / 2;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        kernels::shape_sum(prefix.data(), size.width, size.height, top, shape));
  const double rows = size.height - top;
  set_rates(state, rows * 4 * sizeof(float), rows);
}
BENCHMARK(BM_ShapeSum)->Apply(map_sizes);

void BM_RowPrefixSums(benchmark::State& state) {
  const cv::Mat in = plane_at(size_of(state));
  std::vector<float> out(static_cast<std::size_t>(in.rows) * (in.cols + 1));
  for (auto _ : state) kernels::row_prefix_sums(view(in), out.data());
  set_rates(state, 4.0 * in.total() + 4.0 * out.size(), out.size());
}
BENCHMARK(BM_RowPrefixSums)->Apply(map_sizes);

// One edge over every row at the default radius (trail.edge_radius) and step 1, starting from a
// straight edge at a third of the width; items are the rows' candidate offsets (2 radius + 1
// each); bytes, the prefix entries the candidates read (2 radius + 2 a row), the initial edge
// and the refined one.
void BM_RefineEdge(benchmark::State& state) {
  const cv::Mat evidence = plane_at(size_of(state)) - 0.5f;
  const int w = evidence.cols, n = evidence.rows;
  const TrailConfig& t = Config{}.trail;
  std::vector<float> prefix(static_cast<std::size_t>(n) * (w + 1));
  kernels::row_prefix_sums(view(evidence), prefix.data());
  const std::vector<float> initial(n, static_cast<float>(w) / 3);
  std::vector<float> values(static_cast<std::size_t>(n) * (2 * t.edge_radius + 1)), refined(n);
  std::vector<int> choices(values.size());
  for (auto _ : state)
    kernels::refine_edge(prefix.data(), w, n, initial.data(), t.edge_radius, 1, t.edge_step_cost,
                         t.edge_offset_cost, 1, values.data(), choices.data(), refined.data());
  set_rates(state, 4.0 * n * (2 * t.edge_radius + 2) + 8.0 * n, values.size());
}
BENCHMARK(BM_RefineEdge)->Apply(map_sizes);

// ---- walk_kernels ---------------------------------------------------------------------------

// A detector warmed up on the demo: maps in steady state for the walk.
const DebugMaps& warmed_maps() {
  static const DebugMaps maps = [] {
    static Detector detector{Config{}};
    for (int i = 0; i < sequence().size(); ++i) detector.process(sequence().frame(i).bgr);
    DebugMaps m = detector.debug_maps();
    for (cv::Mat* map : {&m.conspicuity_intensity, &m.backprojection, &m.field})
      *map = map->clone();
    return m;
  }();
  return maps;
}

// A batch of p-ants (state.range(0)) from the bottom rows of the map's middle half, walking the
// default eta steps on the warmed maps; the same walks every iteration. Items are the steps
// walked; bytes, what a step must read and write at least: the neighbourhood of its five fields
// in C, P and B (8 pixels each: 96 bytes), five random draws (20) and the path pixel (16).
void BM_WalkBatch(benchmark::State& state) {
  const Config config;
  const DebugMaps& maps = warmed_maps();
  const cv::Mat& c = maps.conspicuity_intensity;
  const cv::Mat p = maps.field * config.swarm.lambda;
  const SwarmPlan plan(config, c.cols, c.rows);
  const int ants = static_cast<int>(state.range(0)), stride = plan.iterations + 1;
  std::vector<int> x(ants), y(ants), prev(ants), length(ants);
  std::vector<float> sum(ants), appearance(ants);
  std::vector<kernels::PathPixel> paths(static_cast<std::size_t>(ants) * stride);
  std::vector<kernels::BufferedRngStream> rng(
      ants, kernels::BufferedRngStream(0, 0, Feature::kIntensity, 0));
  long steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < ants; ++i) {
      x[i] = c.cols / 4 + (i * c.cols / 2) / ants;
      y[i] = c.rows - 1 - i % 4;
      prev[i] = 2;
      sum[i] = c.at<float>(y[i], x[i]);
      appearance[i] = maps.backprojection.at<float>(y[i], x[i]);
      length[i] = 1;
      paths[static_cast<std::size_t>(i) * stride] = {x[i], y[i], x[i], x[i]};
      rng[i].restart(StreamKey(config.seed, 7, Feature::kIntensity, static_cast<std::uint32_t>(i)));
    }
    kernels::walk_batch(plan, {view(c), view(p), view(maps.backprojection)},
                        {ants, x.data(), y.data(), prev.data(), sum.data(), appearance.data(),
                         length.data(), paths.data(), stride, rng.data()});
    for (int i = 0; i < ants; ++i) steps += length[i] - 1;
  }
  state.SetItemsProcessed(steps);
  state.SetBytesProcessed(steps * (96 + 20 + 16));
}
BENCHMARK(BM_WalkBatch)->ArgName("ants")->Arg(1)->Arg(8)->Arg(64);

// ---- philox ---------------------------------------------------------------------------------

// count blocks of 16 bytes (32: the buffered stream's refill); items are blocks.
void BM_PhiloxBlocks(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const StreamKey key(20110901, 3, Feature::kColour, 17);
  std::vector<std::uint32_t> out(4 * static_cast<std::size_t>(count));
  std::uint32_t first = 0;
  for (auto _ : state) {
    kernels::philox_blocks(key, first, count, out.data());
    first += static_cast<std::uint32_t>(count);
    benchmark::DoNotOptimize(out.data());
  }
  set_rates(state, 16.0 * count, count);
}
BENCHMARK(BM_PhiloxBlocks)->ArgName("blocks")->Arg(32)->Arg(256)->Arg(4096);

// ---- yardsticks -----------------------------------------------------------------------------

// std::memcpy of a buffer of state.range(0) KiB: bytes are read + written. Small buffers stay
// in the caches, large ones stream from memory (the demo's 240 distinct input frames, 221 MB,
// are never in the cache; one frame's maps and planes are).
void BM_MemoryCopy(benchmark::State& state) {
  const std::size_t bytes = static_cast<std::size_t>(state.range(0)) * 1024;
  std::vector<char> from(bytes, 1), to(bytes, 0);
  for (auto _ : state) {
    std::memcpy(to.data(), from.data(), bytes);
    benchmark::ClobberMemory();
  }
  set_rates(state, 2.0 * static_cast<double>(bytes), static_cast<double>(bytes));  // items: bytes
}
BENCHMARK(BM_MemoryCopy)
    ->ArgName("KiB")
    ->Arg(32)
    ->Arg(256)
    ->Arg(1024)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(65536)
    ->Arg(262144);

// Peak single-precision arithmetic of one core on the dispatched target (flops: 2 per FMA lane).
void BM_PeakFma(benchmark::State& state) {
  float sink = 0;
  double flops = 0;
  for (auto _ : state) flops += bench::peak_fma(1 << 16, &sink);
  benchmark::DoNotOptimize(sink);
  state.counters["flops"] = benchmark::Counter(flops, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PeakFma);

}  // namespace
}  // namespace trailswarm

// TRAILSWARM_SIMD pins the kernels' target as for the CLI (docs/profiling.md); the context line
// names the one measured.
int main(int argc, char** argv) {
  trailswarm::simd::apply_simd_environment();
  benchmark::AddCustomContext("simd", trailswarm::simd::active_target().name);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
