// Highway resampling kernels; see map_kernels.cpp for the dispatch pattern. Border pixels go
// through the same vector code on 1-lane vectors, so every target computes the same operations.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/resample_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include "kernels/lanes-inl.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>
#include <utility>

#include "kernels/resample_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// (a + e) + 4 (b + d) + 6 c, unscaled: the 1/256 of both passes is applied once, exactly.
template <class D, class V>
HWY_INLINE V Binomial5(D d, V a, V b, V c, V e, V f) {
  return hn::Add(hn::Add(hn::Add(a, f), hn::Mul(hn::Set(d, 4.0f), hn::Add(b, e))),
                 hn::Mul(hn::Set(d, 6.0f), c));
}

// Vertical pass first (contiguous rows, full source width), so the costlier strided horizontal
// pass runs on half as many rows.
void PyrDownColumns(const float* const* rows, float* dst, int w) {
  for_each_lane_block(0, w, [&](auto d, int x) {
    auto at = [&](int i) { return hn::LoadU(d, rows[i] + x); };
    hn::StoreU(Binomial5(d, at(0), at(1), at(2), at(3), at(4)), d, dst + x);
  });
}

// dst[x] = Binomial5 of src around 2x, scaled by 1/256.
void PyrDownRow(const float* src, int w, float* dst, int dw) {
  auto scaled = [](auto d, auto v) { return hn::Mul(v, hn::Set(d, 1.0f / 256)); };
  auto border = [&](int x) {
    const hn::CappedTag<float, 1> d1;
    auto at = [&](int i) { return hn::Set(d1, src[reflect101(2 * x + i, w)]); };
    hn::StoreU(scaled(d1, Binomial5(d1, at(-2), at(-1), at(0), at(1), at(2))), d1, dst + x);
  };
  // Interior: the three pair loads read src[2x - 2 .. 2x + 3].
  const int first = std::min(1, dw), last = std::max(first, (w - 2) / 2);
  for (int x = 0; x < first; ++x) border(x);
  for_each_lane_block(first, last, [&](auto d, int x) {
    hn::VFromD<decltype(d)> a, b, c, e, f, unused;
    hn::LoadInterleaved2(d, src + 2 * x - 2, a, b);
    hn::LoadInterleaved2(d, src + 2 * x, c, e);
    hn::LoadInterleaved2(d, src + 2 * x + 2, f, unused);
    hn::StoreU(scaled(d, Binomial5(d, a, b, c, e, f)), d, dst + x);
  });
  for (int x = last; x < dw; ++x) border(x);
}

template <class D>
HWY_INLINE hn::VFromD<D> LoadFloat(D d, const float* p) {
  return hn::LoadU(d, p);
}
template <class D>
HWY_INLINE hn::VFromD<D> LoadFloat(D d, const std::uint8_t* p) {
  const hn::Rebind<std::uint8_t, D> d8;
  const hn::Rebind<std::int32_t, D> di;
  return hn::ConvertTo(d, hn::PromoteTo(di, hn::LoadU(d8, p)));
}

template <class D>
HWY_INLINE void StoreFloat(D d, hn::VFromD<D> v, float* p) {
  hn::StoreU(v, d, p);
}
template <class D>
HWY_INLINE void StoreFloat(D d, hn::VFromD<D> v, std::uint8_t* p) {
  const hn::Rebind<std::uint8_t, D> d8;
  const hn::Rebind<std::int32_t, D> di;
  const auto clamped = hn::Min(hn::Max(v, hn::Zero(d)), hn::Set(d, 255.0f));
  hn::StoreU(hn::DemoteTo(d8, hn::ConvertTo(di, hn::Add(clamped, hn::Set(d, 0.5f)))), d8, p);
}

// Rows a pass reads next (none by default): prefetched column by column as this pass goes, so a
// frame too large for the caches arrives before it is needed. Only a hint: no result changes.
template <typename In>
struct RowsAhead {
  const In* first = nullptr;
  std::ptrdiff_t stride = 0;
  int count = 0;
};

// out[x] = sum over taps of weight * row(index)[x], in tap order (zero-weight taps skipped).
template <typename In, typename Out>
HWY_INLINE void ResampleColumns(const In* in, std::ptrdiff_t stride, const std::int32_t* index,
                                const float* weight, std::ptrdiff_t tap_step, int taps, Out* out,
                                int w, RowsAhead<In> ahead = {}) {
  // `count` (1 or 4) vectors from x: four at a time share each tap's set-up, and their sums,
  // independent, overlap.
  auto sums = [&](auto d, int x, auto count) {
    constexpr bool kFour = decltype(count)::value == 4;
    const int n = static_cast<int>(hn::Lanes(d));
    auto a0 = hn::Zero(d), a1 = a0, a2 = a0, a3 = a0;
    if constexpr (kFour) {
      constexpr int kLine = 64;
      const int bytes = 4 * n * static_cast<int>(sizeof(In));
      for (int r = 0; r < ahead.count; ++r)
        for (int b = 0; b < bytes; b += kLine)
          hwy::Prefetch(reinterpret_cast<const char*>(ahead.first + r * ahead.stride + x) + b);
    }
    for (int k = 0; k < taps; ++k) {
      const float wk = weight[k * tap_step];
      if (wk == 0) continue;
      const auto v = hn::Set(d, wk);
      const In* row = in + index[k * tap_step] * stride + x;
      a0 = hn::Add(a0, hn::Mul(v, LoadFloat(d, row)));
      if constexpr (kFour) {
        a1 = hn::Add(a1, hn::Mul(v, LoadFloat(d, row + n)));
        a2 = hn::Add(a2, hn::Mul(v, LoadFloat(d, row + 2 * n)));
        a3 = hn::Add(a3, hn::Mul(v, LoadFloat(d, row + 3 * n)));
      }
    }
    StoreFloat(d, a0, out + x);
    if constexpr (kFour) {
      StoreFloat(d, a1, out + x + n);
      StoreFloat(d, a2, out + x + 2 * n);
      StoreFloat(d, a3, out + x + 3 * n);
    }
  };
  const hn::ScalableTag<float> d;
  const int four = 4 * static_cast<int>(hn::Lanes(d));
  int x = 0;
  for (; x + four <= w; x += four) sums(d, x, std::integral_constant<int, 4>{});
  for_each_lane_block(x, w,
                      [&](auto d1, int x1) { sums(d1, x1, std::integral_constant<int, 1>{}); });
}

// out[i] = sum over taps of weight[k][i] * in[index[k][i]], in tap order, for i in [begin, end).
template <typename T>
HWY_INLINE void GatherRow(const float* in, const ResampleAxis& a, T* out, int begin, int end) {
  const int n = a.out_size;
  for_each_lane_block(begin, end, [&](auto d, int i) {
    const hn::RebindToSigned<decltype(d)> di;
    auto acc = hn::Zero(d);
    for (int k = 0; k < a.taps; ++k)
      acc =
          hn::Add(acc, hn::Mul(hn::LoadU(d, a.weight.data() + k * n + i),
                               hn::GatherIndex(d, in, hn::LoadU(di, a.index.data() + k * n + i))));
    StoreFloat(d, acc, out + i);
  });
}

// GatherRow's sum where output i averages the `factor` pixels from factor * i of a plane: the
// deinterleaving loads give the taps of consecutive outputs, with the same weights and order.
template <typename T>
HWY_INLINE void ShrinkPlane(const float* in, int factor, const float* weight, T* out, int n) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    using V = hn::VFromD<decltype(d)>;
    const float* p = in + factor * i;
    V acc = hn::Zero(d), t0, t1, t2, t3;
    auto add = [&](V t, int k) { acc = hn::Add(acc, hn::Mul(hn::Set(d, weight[k]), t)); };
    switch (factor) {
      case 1:
        add(hn::LoadU(d, p), 0);
        break;
      case 2:
        hn::LoadInterleaved2(d, p, t0, t1);
        add(t0, 0), add(t1, 1);
        break;
      case 3:
        hn::LoadInterleaved3(d, p, t0, t1, t2);
        add(t0, 0), add(t1, 1), add(t2, 2);
        break;
      default:
        hn::LoadInterleaved4(d, p, t0, t1, t2, t3);
        add(t0, 0), add(t1, 1), add(t2, 2), add(t3, 3);
    }
    StoreFloat(d, acc, out + i);
  });
}

// GatherRow's sum for a plane of n pixels doubled (bilinear): outputs 2q and 2q + 1 lie between
// pixels q - 1, q and q, q + 1, for q in [1, n - 1); the two outputs at either end (where the
// edge pixel repeats) are left to GatherRow. weight: the even outputs' two, then the odd ones'.
template <typename T>
HWY_INLINE void DoublePlane(const float* in, const float* weight, T* out, int n) {
  for_each_lane_block(1, n - 1, [&](auto d, int q) {
    auto pair = [&](auto a, auto b, int k) {
      return hn::Add(hn::Add(hn::Zero(d), hn::Mul(hn::Set(d, weight[k]), a)),
                     hn::Mul(hn::Set(d, weight[k + 1]), b));
    };
    const auto before = hn::LoadU(d, in + q - 1), at = hn::LoadU(d, in + q),
               after = hn::LoadU(d, in + q + 1);
    float interleaved[2 * HWY_MAX_BYTES / sizeof(float)];
    hn::StoreInterleaved2(pair(before, at, 0), pair(at, after, 2), d, interleaved);
    const int lanes = static_cast<int>(hn::Lanes(d));
    StoreFloat(d, hn::LoadU(d, interleaved), out + 2 * q);
    StoreFloat(d, hn::LoadU(d, interleaved + lanes), out + 2 * q + lanes);
  });
}

// GatherRow's sum for kPlanes planes (1 or 3, of in_px and out_px floats, one after the other)
// through their Window: each block's source pixels are one vector per plane, and each tap's
// values a lane permutation of it, with the tap's lane indices and weights shared. (Named
// vectors, not arrays: SVE's vectors cannot be array elements.)
template <int kPlanes>
HWY_INLINE void WindowPlanes(const float* in, int in_px, const ResampleAxis::Window& w, int taps,
                             float* out) {
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d)), out_px = w.first_output.back();
  const float* weight = w.weight.data();
  const std::int32_t* offset = w.offset.data();
  for (std::size_t b = 0; b + 1 < w.first_output.size(); ++b) {
    const float* source = in + w.first_source[b];
    const auto s0 = hn::LoadU(d, source);
    const auto s1 = kPlanes == 3 ? hn::LoadU(d, source + in_px) : s0;
    const auto s2 = kPlanes == 3 ? hn::LoadU(d, source + 2 * in_px) : s0;
    auto a0 = hn::Zero(d), a1 = a0, a2 = a0;
    for (int k = 0; k < taps; ++k, weight += lanes, offset += lanes) {
      const auto tap_weight = hn::LoadU(d, weight);
      const auto lane = hn::SetTableIndices(d, offset);
      a0 = hn::Add(a0, hn::Mul(tap_weight, hn::TableLookupLanes(s0, lane)));
      if constexpr (kPlanes == 3) {
        a1 = hn::Add(a1, hn::Mul(tap_weight, hn::TableLookupLanes(s1, lane)));
        a2 = hn::Add(a2, hn::Mul(tap_weight, hn::TableLookupLanes(s2, lane)));
      }
    }
    // A block's lanes past its outputs are overwritten by the next block's, or not stored.
    const int first = w.first_output[b];
    auto store = [&](auto sums, float* plane) {
      if (first + lanes <= out_px) {
        hn::StoreU(sums, d, plane + first);
      } else {
        float last[HWY_MAX_BYTES / sizeof(float)];
        hn::StoreU(sums, d, last);
        std::copy(last, last + (out_px - first), plane + first);
      }
    };
    store(a0, out);
    if constexpr (kPlanes == 3) {
      store(a1, out + out_px);
      store(a2, out + 2 * out_px);
    }
  }
}

// The x pass of one row (in: a.in_size floats). Rows of one or three channels shrunk by an
// integer factor up to 4, or doubled, or with a Window for this target's vectors (float output
// for one channel) avoid the gathers, which cost most of a large frame's resampling (YCOR's
// 1024x544 stills to 640x480: 1.67 -> 0.60 ms); three channels go through planes
// (a.row_scratch() floats).
template <typename T>
HWY_INLINE void ResampleRow(const float* in, const ResampleAxis& a, float* planes, T* out) {
  const ResampleAxis::Window* window =
      a.channels == 3 || std::is_same_v<T, float>
          ? a.window(static_cast<int>(hn::Lanes(hn::ScalableTag<float>())))
          : nullptr;
  if (a.factor == 0 && !a.doubles && !window) return GatherRow(in, a, out, 0, a.out_size);
  const int c = a.channels, n = a.out_size;
  float weight[4];  // the taps' weights shared by the outputs (make_axis checks)
  if (a.doubles)
    for (int k = 0; k < 4; ++k) weight[k] = a.weight[(k % 2) * n + (2 + k / 2) * c];
  else if (a.factor > 0)
    for (int k = 0; k < a.taps; ++k) weight[k] = a.weight[k * n];
  auto plane_pass = [&](const float* plane, auto* result, int in_px) {
    if (a.doubles)
      DoublePlane(plane, weight, result, in_px);
    else
      ShrinkPlane(plane, a.factor, weight, result, in_px / a.factor);
  };
  if (c == 1) {
    if constexpr (std::is_same_v<T, float>)
      if (window) return WindowPlanes<1>(in, a.in_size, *window, a.taps, out);
    plane_pass(in, out, a.in_size);
  } else {
    const int in_px = a.in_size / 3, out_px = n / 3;
    float* source = planes;                  // 3 planes of in_px
    float* sums = source + a.in_size;        // 3 planes of out_px
    float* interleaved = sums + a.out_size;  // out_px pixels
    for_each_lane_block(0, in_px, [&](auto d, int q) {
      hn::VFromD<decltype(d)> b, g, r;
      hn::LoadInterleaved3(d, in + 3 * q, b, g, r);
      hn::StoreU(b, d, source + q);
      hn::StoreU(g, d, source + in_px + q);
      hn::StoreU(r, d, source + 2 * in_px + q);
    });
    if (window)
      WindowPlanes<3>(source, in_px, *window, a.taps, sums);
    else
      for (int k = 0; k < 3; ++k) plane_pass(source + k * in_px, sums + k * out_px, in_px);
    for_each_lane_block(0, out_px, [&](auto d, int p) {
      hn::StoreInterleaved3(hn::LoadU(d, sums + p), hn::LoadU(d, sums + out_px + p),
                            hn::LoadU(d, sums + 2 * out_px + p), d, interleaved + 3 * p);
    });
    for_each_lane_block(
        0, n, [&](auto d, int e) { StoreFloat(d, hn::LoadU(d, interleaved + e), out + e); });
  }
  if (a.doubles) {
    const int ends = std::min(2 * c, n);
    GatherRow(in, a, out, 0, ends);
    GatherRow(in, a, out, n - ends, n);
  }
}

template <typename T>
HWY_INLINE void ResampleT(PlaneView<const T> in, const Resampling& r, float* scratch,
                          PlaneView<T> out) {
  const ResampleAxis &x = r.x, &y = r.y;
  if (r.horizontal_first()) {
    // Each source row once (the gathers are the costly part), into rows at output width;
    // 8-bit rows are converted to float first, after those rows.
    float* rows = scratch;
    float* planes = scratch + static_cast<std::ptrdiff_t>(y.in_size) * x.out_size + x.in_size;
    for (int j = 0; j < y.in_size; ++j) {
      const float* src;
      if constexpr (std::is_same_v<T, float>) {
        src = in.row(j);
      } else {
        float* converted = scratch + static_cast<std::ptrdiff_t>(y.in_size) * x.out_size;
        for_each_lane_block(0, x.in_size, [&](auto d, int i) {
          hn::StoreU(LoadFloat(d, in.row(j) + i), d, converted + i);
        });
        src = converted;
      }
      ResampleRow(src, x, planes, rows + j * x.out_size);
    }
    for (int j = 0; j < y.out_size; ++j)
      ResampleColumns(static_cast<const float*>(rows), x.out_size, y.index.data() + j,
                      y.weight.data() + j, y.out_size, y.taps, out.row(j), x.out_size);
    return;
  }
  // The source rows of output row j + 1 that row j does not read: rows (last(j), last(j + 1)].
  auto last_row = [&](int j) {
    int last = 0;
    for (int k = 0; k < y.taps; ++k)
      if (y.weight[k * y.out_size + j] != 0) last = std::max(last, y.index[k * y.out_size + j]);
    return last;
  };
  int last = last_row(0);
  for (int j = 0; j < y.out_size; ++j) {
    RowsAhead<T> ahead;
    if (j + 1 < y.out_size) {
      const int next = last_row(j + 1);
      if (next > last) ahead = {in.row(last + 1), in.stride, next - last};
      last = std::max(last, next);
    }
    ResampleColumns(in.data, in.stride, y.index.data() + j, y.weight.data() + j, y.out_size, y.taps,
                    scratch, in.width, ahead);
    ResampleRow(scratch, x, scratch + x.in_size, out.row(j));
  }
}

// The grey level (cv::COLOR_BGR2GRAY's weights) of each pixel of an interleaved BGR row, then
// the x pass of a one-channel axis over the pixels.
void ResampleGreyRow(const float* bgr, const ResampleAxis& x, float* grey, float* out) {
  for_each_lane_block(0, x.in_size, [&](auto d, int q) {
    hn::VFromD<decltype(d)> b, g, r;
    hn::LoadInterleaved3(d, bgr + 3 * q, b, g, r);
    const auto weighted =
        hn::Add(hn::Add(hn::Mul(hn::Set(d, 0.114f), b), hn::Mul(hn::Set(d, 0.587f), g)),
                hn::Mul(hn::Set(d, 0.299f), r));
    hn::StoreU(weighted, d, grey + q);
  });
  ResampleRow(grey, x, nullptr, out);
}

void ResampleRowsBytes(PlaneView<const std::uint8_t> in, const ResampleAxis& y, int j, float* out) {
  ResampleColumns(in.data, in.stride, y.index.data() + j, y.weight.data() + j, y.out_size, y.taps,
                  out, in.width);
}

void ResampleFloat(MapView in, const Resampling& r, float* row, MapSpan out) {
  ResampleT(in, r, row, out);
}
void ResampleBytes(PlaneView<const std::uint8_t> in, const Resampling& r, float* row,
                   PlaneView<std::uint8_t> out) {
  ResampleT(in, r, row, out);
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trailswarm::kernels {

HWY_EXPORT(PyrDownRow);
HWY_EXPORT(PyrDownColumns);
HWY_EXPORT(ResampleFloat);
HWY_EXPORT(ResampleBytes);
HWY_EXPORT(ResampleGreyRow);
HWY_EXPORT(ResampleRowsBytes);

int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - i - 2;
  return i;
}

void pyr_down_row(const float* const rows[5], int width, float* row_scratch, float* dst,
                  int dst_width) {
  HWY_DYNAMIC_DISPATCH(PyrDownColumns)(rows, row_scratch, width);
  HWY_DYNAMIC_DISPATCH(PyrDownRow)(row_scratch, width, dst, dst_width);
}

void pyr_down(MapView src, float* row_scratch, MapSpan dst) {
  for (int y = 0; y < dst.height; ++y) {
    const float* rows[5];
    for (int i = 0; i < 5; ++i) rows[i] = src.row(reflect101(2 * y + i - 2, src.height));
    pyr_down_row(rows, src.width, row_scratch, dst.row(y), dst.width);
  }
}

namespace {

using Taps = std::vector<std::pair<int, double>>;  // (source pixel, weight)

// cv::INTER_AREA (computeResizeAreaTab): the source cells [i s, (i+1) s) covers, by overlap.
Taps area_taps(int i, int in, double scale) {
  const double start = i * scale, end = start + scale;
  const double cell = std::min(scale, in - start);
  const int last = std::min(static_cast<int>(std::floor(end)), in - 1);
  const int first = std::min(static_cast<int>(std::ceil(start)), last);
  Taps taps;
  if (first - start > 1e-3) taps.emplace_back(first - 1, (first - start) / cell);
  for (int s = first; s < last; ++s) taps.emplace_back(s, 1 / cell);
  if (end - last > 1e-3) taps.emplace_back(last, std::min(std::min(end - last, 1.0), cell) / cell);
  return taps;
}

// cv::INTER_LINEAR: between the two source pixel centres around (i + 0.5) s - 0.5, clamped.
Taps linear_taps(int i, int in, double scale) {
  const float f = static_cast<float>((i + 0.5) * scale - 0.5);
  int s = static_cast<int>(std::floor(f));
  float a = f - s;
  if (s < 0) s = 0, a = 0;
  if (s >= in - 1) s = in - 1, a = 0;
  if (a == 0) return {{s, 1.0}};
  return {{s, 1.0 - a}, {s + 1, a}};
}

// The blocks of ResampleAxis::Window for vectors of `lanes` floats, greedily: each block takes
// output pixels while their taps lie within `lanes` source pixels from its first one (moved
// back where the vector would pass the last source pixel). None when some output's taps span
// more than that, or the axis is narrower than a vector.
std::optional<ResampleAxis::Window> make_window(const ResampleAxis& a, int lanes) {
  const int c = a.channels, in = a.in_size / c, out = a.out_size / c, n = a.out_size;
  if (in < lanes) return std::nullopt;
  auto source = [&](int k, int i) { return a.index[k * n + i * c] / c; };
  auto last_source = [&](int i) {
    int last = 0;
    for (int k = 0; k < a.taps; ++k) last = std::max(last, source(k, i));
    return last;
  };
  ResampleAxis::Window w;
  w.lanes = lanes;
  for (int i = 0; i < out;) {
    const int first = std::min(source(0, i), in - lanes);
    int end = i;
    while (end < out && end - i < lanes && source(0, end) >= first &&
           last_source(end) - first < lanes)
      ++end;
    if (end == i) return std::nullopt;
    w.first_output.push_back(i);
    w.first_source.push_back(first);
    for (int k = 0; k < a.taps; ++k)
      for (int l = 0; l < lanes; ++l) {
        const bool used = i + l < end;
        w.offset.push_back(used ? source(k, i + l) - first : 0);
        w.weight.push_back(used ? a.weight[k * n + (i + l) * c] : 0.0f);
      }
    i = end;
  }
  w.first_output.push_back(out);
  return w;
}

ResampleAxis make_axis(int in, int out, int channels) {
  std::vector<Taps> taps(out);
  const double scale = static_cast<double>(in) / out;
  for (int i = 0; i < out; ++i)
    taps[i] = in == out  ? Taps{{i, 1.0}}
              : in > out ? area_taps(i, in, scale)
                         : linear_taps(i, in, scale);
  ResampleAxis axis;
  axis.in_size = in * channels;
  axis.out_size = out * channels;
  axis.channels = channels;
  for (const Taps& t : taps) axis.taps = std::max(axis.taps, static_cast<int>(t.size()));
  const int n = axis.out_size;
  axis.index.resize(static_cast<std::size_t>(axis.taps) * n);
  axis.weight.resize(axis.index.size());
  for (int i = 0; i < out; ++i)
    for (int k = 0; k < axis.taps; ++k)
      for (int c = 0; c < channels; ++c) {
        const int e = k * n + i * channels + c;
        const bool used = k < static_cast<int>(taps[i].size());
        // Unused taps repeat the last source pixel with weight 0 (adding 0 changes nothing).
        axis.index[e] = (used ? taps[i][k].first : taps[i].back().first) * channels + c;
        axis.weight[e] = used ? static_cast<float>(taps[i][k].second) : 0.0f;
      }
  if (channels != 1 && channels != 3) return axis;
  // The gather-free x pass takes the weights from one output of each kind: all must share them.
  const int factor = in / out;
  if (in % out == 0 && factor <= 4 && axis.taps == factor) {
    bool shared = true;
    for (int k = 0; k < axis.taps; ++k)
      for (int e = 0; e < n; ++e) shared &= axis.weight[k * n + e] == axis.weight[k * n];
    if (shared) axis.factor = factor;
  }
  if (out == 2 * in && in >= 2) {
    // Pixel i in [2, out - 2) lies between pixels i / 2 - 1 and i / 2 (even i) or i / 2 and
    // i / 2 + 1 (odd i), with the weights of pixel 2 or 3.
    bool shared = axis.taps == 2;
    for (int i = 2; i < out - 2 && shared; ++i)
      for (int k = 0; k < 2; ++k)
        for (int ch = 0; ch < channels; ++ch) {
          const int e = k * n + i * channels + ch, first = k * n + (2 + i % 2) * channels + ch;
          shared &= axis.index[e] == (i / 2 - 1 + i % 2 + k) * channels + ch &&
                    axis.weight[e] == axis.weight[first];
        }
    axis.doubles = shared;
  }
  if (axis.factor == 0 && !axis.doubles)
    for (int lanes = 4; lanes <= 64; lanes *= 2)
      if (auto w = make_window(axis, lanes)) axis.windows.push_back(std::move(*w));
  return axis;
}

}  // namespace

Resampling make_resampling(int in_width, int in_height, int out_width, int out_height,
                           int channels) {
  return {make_axis(in_width, out_width, channels), make_axis(in_height, out_height, 1)};
}

void resample_rows(PlaneView<const std::uint8_t> in, const ResampleAxis& y, int j, float* out) {
  HWY_DYNAMIC_DISPATCH(ResampleRowsBytes)(in, y, j, out);
}

void resample_grey_row(const float* bgr, const ResampleAxis& x, float* grey, float* out) {
  HWY_DYNAMIC_DISPATCH(ResampleGreyRow)(bgr, x, grey, out);
}

void resample(MapView in, const Resampling& r, float* scratch, MapSpan out) {
  HWY_DYNAMIC_DISPATCH(ResampleFloat)(in, r, scratch, out);
}

void resample(PlaneView<const std::uint8_t> in, const Resampling& r, float* scratch,
              PlaneView<std::uint8_t> out) {
  HWY_DYNAMIC_DISPATCH(ResampleBytes)(in, r, scratch, out);
}

}  // namespace trailswarm::kernels
#endif  // HWY_ONCE
