// Highway kernels of the neural field; see map_kernels.cpp for the dispatch pattern.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/field_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/lanes-inl.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "kernels/field_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// t_0 p[0] + sum_i t_i (p[-i] + p[+i]) for a symmetric kernel (t points at the centre tap;
// samples `step` apart): half the multiplies of the plain sum.
template <class D>
HWY_INLINE hn::Vec<D> SymmetricSum(D d, const float* p, std::ptrdiff_t step, const float* t,
                                   int radius) {
  auto acc = hn::Mul(hn::Set(d, t[0]), hn::LoadU(d, p));
  for (int i = 1; i <= radius; ++i)
    acc = hn::Add(acc, hn::Mul(hn::Set(d, t[i]),
                               hn::Add(hn::LoadU(d, p - i * step), hn::LoadU(d, p + i * step))));
  return acc;
}

// dst[x] = SymmetricSum at p + x for x in [0, count). Four vectors at a time with independent
// accumulators hide the add latency; every lane still sees exactly SymmetricSum's operations.
void ConvolveSymmetric(const float* p, std::ptrdiff_t step, const float* t, int radius, float* dst,
                       int count) {
  const hn::ScalableTag<float> d;
  const int n = static_cast<int>(hn::Lanes(d));
  int x = 0;
  for (; x + 4 * n <= count; x += 4 * n) {
    const float* q = p + x;
    const auto t0 = hn::Set(d, t[0]);
    auto a0 = hn::Mul(t0, hn::LoadU(d, q)), a1 = hn::Mul(t0, hn::LoadU(d, q + n));
    auto a2 = hn::Mul(t0, hn::LoadU(d, q + 2 * n)), a3 = hn::Mul(t0, hn::LoadU(d, q + 3 * n));
    for (int i = 1; i <= radius; ++i) {
      const auto ti = hn::Set(d, t[i]);
      const float* lo = q - i * step;
      const float* hi = q + i * step;
      a0 = hn::Add(a0, hn::Mul(ti, hn::Add(hn::LoadU(d, lo), hn::LoadU(d, hi))));
      a1 = hn::Add(a1, hn::Mul(ti, hn::Add(hn::LoadU(d, lo + n), hn::LoadU(d, hi + n))));
      a2 = hn::Add(a2, hn::Mul(ti, hn::Add(hn::LoadU(d, lo + 2 * n), hn::LoadU(d, hi + 2 * n))));
      a3 = hn::Add(a3, hn::Mul(ti, hn::Add(hn::LoadU(d, lo + 3 * n), hn::LoadU(d, hi + 3 * n))));
    }
    hn::StoreU(a0, d, dst + x);
    hn::StoreU(a1, d, dst + x + n);
    hn::StoreU(a2, d, dst + x + 2 * n);
    hn::StoreU(a3, d, dst + x + 3 * n);
  }
  for_each_lane_block(x, count, [&](auto d, int x) {
    hn::StoreU(SymmetricSum(d, p + x, step, t, radius), d, dst + x);
  });
}

// Source coordinates of row y under the 3x3 map h (row-major): for each x,
// sx = ((h0 x + h1 y) + h2) / z and sy likewise, z = (h6 x + h7 y) + h8, in double.
void ProjectRow(const double* h, int y, int w, double* sx, double* sy) {
  const hn::ScalableTag<double> dd;
  const hn::CappedTag<double, 1> d1;
  const double fy = y;
  auto block = [&](auto d, int x) {
    const auto xs = IotaFrom(d, x);
    auto affine = [&](int row) {
      return hn::Add(hn::Add(hn::Mul(hn::Set(d, h[3 * row]), xs), hn::Set(d, h[3 * row + 1] * fy)),
                     hn::Set(d, h[3 * row + 2]));
    };
    const auto z = affine(2);
    hn::StoreU(hn::Div(affine(0), z), d, sx + x);
    hn::StoreU(hn::Div(affine(1), z), d, sy + x);
  };
  const int lanes = static_cast<int>(hn::Lanes(dd));
  int x = 0;
  for (; x + lanes <= w; x += lanes) block(dd, x);
  for (; x < w; ++x) block(d1, x);
}

// out[i] = the bilinear sample of src at (sx[i], sy[i]), taps outside src reading 0, and 0 where
// the point lies outside (-1, w) x (-1, h); the interpolation in float, as the plain loop of
// warp_bilinear_row (field_kernels.hpp).
void WarpBilinearRow(const float* src, std::ptrdiff_t stride, int w, int h, const double* sx,
                     const double* sy, int n, float* out) {
  auto block = [&](auto dd, int i) {
    const hn::Rebind<float, decltype(dd)> df;
    const hn::Rebind<std::int32_t, decltype(dd)> di;
    auto x = hn::LoadU(dd, sx + i), y = hn::LoadU(dd, sy + i);
    const auto inside = hn::And(hn::And(hn::Gt(x, hn::Set(dd, -1.0)), hn::Lt(x, hn::Set(dd, w))),
                                hn::And(hn::Gt(y, hn::Set(dd, -1.0)), hn::Lt(y, hn::Set(dd, h))));
    // A point outside (or NaN) moves to (-2, -2), whose four taps all read 0: the sample is 0.
    x = hn::IfThenElse(inside, x, hn::Set(dd, -2.0));
    y = hn::IfThenElse(inside, y, hn::Set(dd, -2.0));
    const auto x0 = hn::Floor(x), y0 = hn::Floor(y);
    const auto fx = hn::DemoteTo(df, hn::Sub(x, x0)), fy = hn::DemoteTo(df, hn::Sub(y, y0));
    const auto ix = hn::DemoteTo(di, x0), iy = hn::DemoteTo(di, y0);
    const auto one = hn::Set(di, 1), zero = hn::Zero(di);
    auto tap = [&](auto tx, auto ty) {
      const auto minus_one = hn::Set(di, -1);  // (integer Gt only: x86 lacks Ge before AVX3)
      const auto valid = hn::And(hn::And(hn::Gt(tx, minus_one), hn::Gt(hn::Set(di, w), tx)),
                                 hn::And(hn::Gt(ty, minus_one), hn::Gt(hn::Set(di, h), ty)));
      const auto cx = hn::Min(hn::Max(tx, zero), hn::Set(di, w - 1));
      const auto cy = hn::Min(hn::Max(ty, zero), hn::Set(di, h - 1));
      const auto index = hn::Add(hn::Mul(cy, hn::Set(di, static_cast<std::int32_t>(stride))), cx);
      return hn::IfThenElseZero(hn::RebindMask(df, valid), hn::GatherIndex(df, src, index));
    };
    const auto a = tap(ix, iy), b = tap(hn::Add(ix, one), iy);
    const auto c = tap(ix, hn::Add(iy, one)), e = tap(hn::Add(ix, one), hn::Add(iy, one));
    const auto top = hn::Add(a, hn::Mul(fx, hn::Sub(b, a)));
    const auto bottom = hn::Add(c, hn::Mul(fx, hn::Sub(e, c)));
    hn::StoreU(hn::Add(top, hn::Mul(fy, hn::Sub(bottom, top))), df, out + i);
  };
  const hn::ScalableTag<double> dd;
  const int lanes = static_cast<int>(hn::Lanes(dd));
  int i = 0;
  for (; i + lanes <= n; i += lanes) block(dd, i);
  for (; i < n; ++i) block(hn::CappedTag<double, 1>(), i);
}

void EulerRow(float* u, const float* e, const float* inh, const float* s, int w,
              const EulerCoefficients& k) {
  for_each_lane_block(0, w, [&](auto d, int x) {
    const auto lateral =
        hn::Mul(hn::Set(d, k.coupling),
                hn::Sub(hn::Mul(hn::Set(d, k.gain_excitation), hn::LoadU(d, e + x)),
                        hn::Mul(hn::Set(d, k.gain_inhibition), hn::LoadU(d, inh + x))));
    const auto ux = hn::LoadU(d, u + x);
    const auto drive = hn::Add(hn::Add(hn::Add(hn::Neg(ux), lateral),
                                       hn::Mul(hn::Set(d, k.input_gain), hn::LoadU(d, s + x))),
                               hn::Set(d, k.resting_level));
    hn::StoreU(hn::Add(ux, hn::Mul(hn::Set(d, k.dt), drive)), d, u + x);
  });
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trailswarm::kernels {

HWY_EXPORT(ConvolveSymmetric);
HWY_EXPORT(ProjectRow);
HWY_EXPORT(EulerRow);
HWY_EXPORT(WarpBilinearRow);

std::vector<float> gaussian_taps(float sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> taps(2 * radius + 1);
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += std::exp(-0.5 * i * i / (sigma * sigma));
  for (int i = -radius; i <= radius; ++i)
    taps[i + radius] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)) / sum);
  return taps;
}

ConvolutionScratch::ConvolutionScratch(int width, int height, int max_radius)
    : width(width),
      height(height),
      max_radius(max_radius),
      row(static_cast<std::size_t>(width + 2 * max_radius)),
      rows(static_cast<std::size_t>(height + 2 * max_radius) * width) {}

NonzeroBox nonzero_box(MapView in) {
  NonzeroBox box{in.width, 0, 0, 0};  // y1 stays 0 until a row with such a pixel
  auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  for (int y = 0; y < in.height; ++y) {
    const float* row = in.row(y);
    std::uint32_t any = 0;
    for (int x = 0; x < in.width; ++x) any |= bits(row[x]);
    if (any == 0) continue;
    int first = 0, end = in.width;
    while (bits(row[first]) == 0) ++first;
    while (bits(row[end - 1]) == 0) --end;
    box.x0 = std::min(box.x0, first);
    box.x1 = std::max(box.x1, end);
    if (box.y1 == 0) box.y0 = y;
    box.y1 = y + 1;
  }
  return box.y1 == 0 ? NonzeroBox{0, 0, 0, 0} : box;
}

namespace {

void fill_zero(float* p, int n) {
  std::fill(p, p + n, 0.0f);
}

}  // namespace

void separable_convolve(MapView in, const std::vector<float>& taps, ConvolutionScratch& scratch,
                        MapSpan out) {
  separable_convolve(in, nonzero_box(in), taps, scratch, out);
}

void separable_convolve(MapView in, const NonzeroBox& box, const std::vector<float>& taps,
                        ConvolutionScratch& scratch, MapSpan out) {
  const int radius = static_cast<int>(taps.size() / 2);
  const int w = in.width, h = in.height;
  if (w > scratch.width || h > scratch.height || radius > scratch.max_radius)
    throw std::invalid_argument("separable_convolve: scratch too small for the map or taps");
  if (std::any_of(taps.begin(), taps.end(), [](float t) { return !(t >= 0); }))
    throw std::invalid_argument("separable_convolve: taps must be non-negative");
  const float* centre_tap = taps.data() + radius;
  // With non-negative taps, an output whose window holds only +0 inputs is exactly +0, as the
  // full sums would make it: only the box of non-zero inputs grown by the radius is computed
  // (the field's F is zero on most of the map), with the same sums per pixel as everywhere.
  int x0 = std::max(0, box.x0 - radius), x1 = std::min(w, box.x1 + radius);
  // Widened to a multiple of 16 columns (the widest x86 vector's lanes): a column left to the
  // kernel's single-lane tail costs as much as a whole vector.
  if (const int width = (x1 - x0 + 15) / 16 * 16; width >= w) {
    x0 = 0;
    x1 = w;
  } else {
    x1 = std::min(w, x0 + width);
    x0 = x1 - width;
  }
  const int y0 = std::max(0, box.y0 - radius), y1 = std::min(h, box.y1 + radius);
  const int span_width = box.y1 > box.y0 ? x1 - x0 : 0;
  // The input row between `radius` zeros on either side.
  float* row = scratch.row.data();
  fill_zero(row, radius);
  fill_zero(row + radius + w, radius);
  // The row pass's output, rows of w, between `radius` zero rows above and below; of each row
  // only [x0, x1) is written and read, and of the map's rows those the column pass reads:
  // computed on the box's rows, zero on up to 2 radius rows either side.
  float* rows = scratch.rows.data();
  auto pass_row = [&](int y) { return rows + std::size_t(radius + y) * w; };
  fill_zero(rows, radius * w);
  fill_zero(pass_row(h), radius * w);
  for (int y = std::max(0, box.y0 - 2 * radius); y < box.y0; ++y)
    fill_zero(pass_row(y) + x0, span_width);
  for (int y = box.y0; y < box.y1; ++y) {
    std::copy_n(in.row(y), w, row + radius);
    HWY_DYNAMIC_DISPATCH(ConvolveSymmetric)
    (row + radius + x0, 1, centre_tap, radius, pass_row(y) + x0, span_width);
  }
  for (int y = box.y1; y < std::min(h, box.y1 + 2 * radius); ++y)
    fill_zero(pass_row(y) + x0, span_width);
  for (int y = 0; y < h; ++y) {
    float* dst = out.row(y);
    if (y < y0 || y >= y1 || span_width == 0) {
      fill_zero(dst, w);
      continue;
    }
    fill_zero(dst, x0);
    HWY_DYNAMIC_DISPATCH(ConvolveSymmetric)
    (pass_row(y) + x0, w, centre_tap, radius, dst + x0, span_width);
    fill_zero(dst + x1, w - x1);
  }
}

void project_row(const cv::Matx33d& h, int y, int w, double* sx, double* sy) {
  HWY_DYNAMIC_DISPATCH(ProjectRow)(h.val, y, w, sx, sy);
}

void warp_bilinear_row(MapView src, const double* sx, const double* sy, int n, float* out) {
  HWY_DYNAMIC_DISPATCH(WarpBilinearRow)
  (src.data, src.stride, src.width, src.height, sx, sy, n, out);
}

void euler_step(MapSpan u, MapView excitation, MapView inhibition, MapView s,
                const EulerCoefficients& k) {
  for (int y = 0; y < u.height; ++y) HWY_DYNAMIC_DISPATCH(EulerRow)
  (u.row(y), excitation.row(y), inhibition.row(y), s.row(y), u.width, k);
}

}  // namespace trailswarm::kernels
#endif  // HWY_ONCE
