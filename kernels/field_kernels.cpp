// Highway kernels of the neural field; see map_kernels.cpp for the dispatch pattern.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/field_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/lanes-inl.h"

#include <algorithm>
#include <cmath>

#include "kernels/field_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Horizontal pass of one row. Taps falling outside the row are skipped; skipping a zero term
// leaves the sum unchanged, so interior (vector) and border (scalar) pixels agree with a
// zero-padded convolution.
void ConvolveRow(const float* src, const float* taps, int radius, float* dst, int w) {
  auto border = [&](int x) {
    const int lo = std::max(-radius, -x), hi = std::min(radius, w - 1 - x);
    float acc = 0;
    for (int i = lo; i <= hi; ++i) acc += taps[i + radius] * src[x + i];
    dst[x] = acc;
  };
  const int first = std::min(radius, w), last = std::max(first, w - radius);
  for (int x = 0; x < first; ++x) border(x);
  for_each_lane_block(first, last, [&](auto d, int x) {
    auto acc = hn::Zero(d);
    for (int i = -radius; i <= radius; ++i)
      acc = hn::Add(acc, hn::Mul(hn::Set(d, taps[i + radius]), hn::LoadU(d, src + x + i)));
    hn::StoreU(acc, d, dst + x);
  });
  for (int x = last; x < w; ++x) border(x);
}

// dst = sum over the rows' taps, accumulated in tap order (rows outside the map are skipped).
void ConvolveColumns(const float* first_row, std::ptrdiff_t stride, const float* taps, int count,
                     float* dst, int w) {
  for_each_lane_block(0, w, [&](auto d, int x) {
    auto acc = hn::Zero(d);
    for (int i = 0; i < count; ++i)
      acc = hn::Add(acc, hn::Mul(hn::Set(d, taps[i]), hn::LoadU(d, first_row + i * stride + x)));
    hn::StoreU(acc, d, dst + x);
  });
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

HWY_EXPORT(ConvolveRow);
HWY_EXPORT(ConvolveColumns);
HWY_EXPORT(EulerRow);

std::vector<float> gaussian_taps(float sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> taps(2 * radius + 1);
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += std::exp(-0.5 * i * i / (sigma * sigma));
  for (int i = -radius; i <= radius; ++i)
    taps[i + radius] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)) / sum);
  return taps;
}

void separable_convolve(MapView in, const std::vector<float>& taps, MapSpan scratch, MapSpan out) {
  const int radius = static_cast<int>(taps.size() / 2);
  const int w = in.width, h = in.height;
  for (int y = 0; y < h; ++y)
    HWY_DYNAMIC_DISPATCH(ConvolveRow)(in.row(y), taps.data(), radius, scratch.row(y), w);
  for (int y = 0; y < h; ++y) {
    const int lo = std::max(-radius, -y), hi = std::min(radius, h - 1 - y);
    HWY_DYNAMIC_DISPATCH(ConvolveColumns)
    (scratch.row(y + lo), scratch.stride, taps.data() + lo + radius, hi - lo + 1, out.row(y), w);
  }
}

void euler_step(MapSpan u, MapView excitation, MapView inhibition, MapView s,
                const EulerCoefficients& k) {
  for (int y = 0; y < u.height; ++y) HWY_DYNAMIC_DISPATCH(EulerRow)
  (u.row(y), excitation.row(y), inhibition.row(y), s.row(y), u.width, k);
}

}  // namespace trailswarm::kernels
#endif  // HWY_ONCE
