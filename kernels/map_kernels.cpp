// One source, compiled once per SIMD target by Highway and dispatched at run time. Every kernel
// is written once as a template over the vector tag and applied to full vectors and then, for
// the tail, to 1-lane vectors, so all targets (and the scalar one) compute the same IEEE
// operations in the same order: results are bit-identical across targets.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/map_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/lanes-inl.h"

#include <algorithm>
#include <cmath>

#include "kernels/map_kernels.hpp"
#include "kernels/trail_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// b + g + r of the Lanes(di) BGR pixels at bgr, in di's integer lanes (16 bits or more).
template <class DI>
hn::VFromD<DI> ChannelSum(DI di, const std::uint8_t* bgr) {
  const hn::Rebind<std::uint8_t, DI> d8;
  hn::VFromD<decltype(d8)> b, g, r;
  hn::LoadInterleaved3(d8, bgr, b, g, r);
  return hn::Add(hn::Add(hn::PromoteTo(di, b), hn::PromoteTo(di, g)), hn::PromoteTo(di, r));
}

// Lane-wise over the row, then across the lanes once; in 16-bit lanes (a sum is at most 765), so
// a vector holds twice the pixels of 32-bit ones. Full vectors, then vectors of 8 lanes (a short
// row's tail), then single pixels.
int MaxChannelSum(const std::uint8_t* bgr, int n) {
  int i = 0, result = 0;
  auto vectors = [&](auto d) {
    const int lanes = static_cast<int>(hn::Lanes(d));
    auto best = hn::Zero(d);
    for (; i + lanes <= n; i += lanes) best = hn::Max(best, ChannelSum(d, bgr + 3 * i));
    result = std::max(result, static_cast<int>(hn::GetLane(hn::MaxOfLanes(d, best))));
  };
  vectors(hn::ScalableTag<std::uint16_t>());
  vectors(hn::CappedTag<std::uint16_t, 8>());
  for (; i < n; ++i) result = std::max(result, bgr[3 * i] + bgr[3 * i + 1] + bgr[3 * i + 2]);
  return result;
}

void GreyAndSquare(const std::uint8_t* bgr, int n, float* grey, float* square) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    const hn::Rebind<std::int32_t, decltype(d)> di;
    const auto v = hn::Div(hn::ConvertTo(d, ChannelSum(di, bgr + 3 * i)), hn::Set(d, 3.0f));
    hn::StoreU(v, d, grey + i);
    hn::StoreU(hn::Mul(v, v), d, square + i);
  });
}

void IttiChannels(const std::uint8_t* bgr, int n, float colour_floor, float* intensity, float* rg,
                  float* by) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    const hn::Rebind<std::uint8_t, decltype(d)> d8;
    const hn::Rebind<std::int32_t, decltype(d)> di;
    hn::VFromD<decltype(d8)> b8, g8, r8;
    hn::LoadInterleaved3(d8, bgr + 3 * i, b8, g8, r8);
    // In 8-bit levels, where every sum and half below is exact: R, G, B and Y of r, g, b
    // normalised by I are those of the levels times 3 / (r + g + b), so one division a pixel
    // (that scale) instead of one per channel and one for I.
    const auto b = hn::ConvertTo(d, hn::PromoteTo(di, b8));
    const auto g = hn::ConvertTo(d, hn::PromoteTo(di, g8));
    const auto r = hn::ConvertTo(d, hn::PromoteTo(di, r8));
    const auto sum = hn::Add(hn::Add(r, g), b);
    // sum * fl(1/765) is the float sum / 765 for every sum 0..765 (the tests check each one),
    // and a product costs less than a division.
    const auto I = hn::Mul(sum, hn::Set(d, 1.0f / 765.0f));
    hn::StoreU(I, d, intensity + i);
    // Where I > floor, normalise by I; elsewhere the chromatic channels are 0.
    const auto coloured = hn::Gt(I, hn::Set(d, colour_floor));
    const auto scale = hn::Div(hn::Set(d, 3.0f), hn::IfThenElse(coloured, sum, hn::Set(d, 1.0f)));
    const auto half = hn::Set(d, 0.5f), zero = hn::Zero(d);
    const auto R = hn::Max(zero, hn::Sub(r, hn::Mul(hn::Add(g, b), half)));
    const auto G = hn::Max(zero, hn::Sub(g, hn::Mul(hn::Add(r, b), half)));
    const auto B = hn::Max(zero, hn::Sub(b, hn::Mul(hn::Add(r, g), half)));
    const auto Y = hn::Max(
        zero,
        hn::Sub(hn::Sub(hn::Mul(hn::Add(r, g), half), hn::Mul(hn::Abs(hn::Sub(r, g)), half)), b));
    hn::StoreU(hn::IfThenElseZero(coloured, hn::Mul(hn::Sub(R, G), scale)), d, rg + i);
    hn::StoreU(hn::IfThenElseZero(coloured, hn::Mul(hn::Sub(B, Y), scale)), d, by + i);
  });
}

// out = |centre + sign surround|, its extremes folded into *lo and *hi as MinMaxRow folds them.
void CentreSurround(const float* centre, const float* surround, float sign, float* out, int n,
                    float* lo, float* hi) {
  auto difference = [&](auto d, int i) {
    const auto c = hn::LoadU(d, centre + i), s = hn::LoadU(d, surround + i);
    const auto v = hn::Abs(hn::Add(c, hn::Mul(hn::Set(d, sign), s)));
    hn::StoreU(v, d, out + i);
    return v;
  };
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  auto low = hn::Set(d, *lo), high = hn::Set(d, *hi);
  int i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto v = difference(d, i);
    low = hn::Min(low, v);
    high = hn::Max(high, v);
  }
  *lo = hn::GetLane(hn::MinOfLanes(d, low));
  *hi = hn::GetLane(hn::MaxOfLanes(d, high));
  const hn::CappedTag<float, 1> d1;
  for (; i < n; ++i) {
    const float v = hn::GetLane(difference(d1, i));
    *lo = std::min(*lo, v);
    *hi = std::max(*hi, v);
  }
}

// The row's extremes folded into *lo and *hi: lane-wise over the row, then across the lanes once
// (min and max are exact, so any grouping gives the same values).
void MinMaxRow(const float* row, int n, float* lo, float* hi) {
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  auto low = hn::Set(d, *lo), high = hn::Set(d, *hi);
  int i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto v = hn::LoadU(d, row + i);
    low = hn::Min(low, v);
    high = hn::Max(high, v);
  }
  *lo = hn::GetLane(hn::MinOfLanes(d, low));
  *hi = hn::GetLane(hn::MaxOfLanes(d, high));
  for (; i < n; ++i) {
    *lo = std::min(*lo, row[i]);
    *hi = std::max(*hi, row[i]);
  }
}

// max(0, every value in rows [y0, y1] and columns [x0, x1]), rows `stride` floats apart.
float RectangleMax(const float* first, std::ptrdiff_t stride, int columns, int rows) {
  const hn::ScalableTag<float> d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  auto best = hn::Zero(d);
  auto best1 = hn::Zero(d1);
  for (int y = 0; y < rows; ++y) {
    const float* row = first + y * stride;
    int x = 0;
    for (; x + lanes <= columns; x += lanes) best = hn::Max(best, hn::LoadU(d, row + x));
    if (x == columns) continue;
    if (columns >= lanes)  // a last vector ending at the last column (max does not mind overlap)
      best = hn::Max(best, hn::LoadU(d, row + columns - lanes));
    else
      for (; x < columns; ++x) best1 = hn::Max(best1, hn::LoadU(d1, row + x));
  }
  return std::max(hn::GetLane(hn::MaxOfLanes(d, best)), hn::GetLane(best1));
}

void ColumnSums(const float* first, std::ptrdiff_t stride, int columns, int rows, float* out) {
  for_each_lane_block(0, columns, [&](auto d, int x) {
    auto sum = hn::Zero(d);
    for (int y = 0; y < rows; ++y) sum = hn::Add(sum, hn::LoadU(d, first + y * stride + x));
    hn::StoreU(sum, d, out + x);
  });
}

void WindowMeansRow(const float* column_sums, int n, int half_width, int rows, float* out) {
  const auto clipped = [&](int k) {  // a window cut by the row's ends
    const int x0 = std::max(0, k - half_width), x1 = std::min(n - 1, k + half_width);
    float sum = 0;
    for (int x = x0; x <= x1; ++x) sum += column_sums[x];
    out[k] = sum / static_cast<float>((x1 - x0 + 1) * rows);
  };
  const int first = std::min(half_width, n), last = std::max(first, n - half_width);
  for (int k = 0; k < first; ++k) clipped(k);
  const float area = static_cast<float>((2 * half_width + 1) * rows);
  for_each_lane_block(first, last, [&](auto d, int k) {
    auto sum = hn::Zero(d);
    for (int x = k - half_width; x <= k + half_width; ++x)
      sum = hn::Add(sum, hn::LoadU(d, column_sums + x));
    hn::StoreU(hn::Div(sum, hn::Set(d, area)), d, out + k);
  });
  for (int k = last; k < n; ++k) clipped(k);
}

// row = range > 0 ? (row - lo) / range : 0
void RescaleRow(float* row, int n, float lo, float range, bool constant) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    const auto v = hn::LoadU(d, row + i);
    hn::StoreU(constant ? hn::Zero(d) : hn::Div(hn::Sub(v, hn::Set(d, lo)), hn::Set(d, range)), d,
               row + i);
  });
}

void AccumulateScaledRow(const float* src, float weight, float* dst, int n) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    hn::StoreU(hn::Add(hn::LoadU(d, dst + i), hn::Mul(hn::Set(d, weight), hn::LoadU(d, src + i))),
               d, dst + i);
  });
}

void Clamp01Row(const float* src, float* dst, int n) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    hn::StoreU(hn::Min(hn::Max(hn::LoadU(d, src + i), hn::Zero(d)), hn::Set(d, 1.0f)), d, dst + i);
  });
}

void ScaleRow(const float* src, float a, float* dst, int n) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    hn::StoreU(hn::Mul(hn::Set(d, a), hn::LoadU(d, src + i)), d, dst + i);
  });
}

void AverageRow(const float* a, const float* b, float* dst, int n) {
  for_each_lane_block(0, n, [&](auto d, int i) {
    const auto half = hn::Set(d, 0.5f);
    hn::StoreU(hn::Add(hn::Mul(half, hn::LoadU(d, a + i)), hn::Mul(half, hn::LoadU(d, b + i))), d,
               dst + i);
  });
}

// local_maxima_row (map_kernels.hpp). A row's tail (n not a multiple of the lanes) is one more
// full vector, ending at n, with the lanes done already masked off: one lane at a time, a 158-
// pixel row's 14-pixel tail cost more than its 9 vectors.
int LocalMaximaRow(const float* above, const float* row, const float* below, int n, float threshold,
                   bool strict_before, std::int32_t* found) {
  int count = 0;
  // The maxima among the lanes `fresh` of the vector from i, appended in lane order.
  auto block = [&](auto d, int i, auto fresh) {
    const hn::RebindToSigned<decltype(d)> di;
    const auto v = hn::LoadU(d, row + i);
    // Above the neighbours before it in raster order (strictly, or at least equal to them) ...
    auto before = [&](auto neighbour) {
      return strict_before ? hn::Gt(v, neighbour) : hn::Ge(v, neighbour);
    };
    auto is_max = hn::And(fresh, hn::Gt(v, hn::Set(d, threshold)));
    for (int dx = -1; dx <= 1; ++dx) {
      is_max = hn::And(is_max, before(hn::LoadU(d, above + i + dx)));
      is_max = hn::And(is_max, hn::Ge(v, hn::LoadU(d, below + i + dx)));  // ... and after it
    }
    is_max = hn::And(is_max, before(hn::LoadU(d, row + i - 1)));
    is_max = hn::And(is_max, hn::Ge(v, hn::LoadU(d, row + i + 1)));
    if (hn::AllFalse(d, is_max)) return;  // most vectors: maxima are few
    // (Compress and a store, not CompressStore: its masked store is slow on some x86 cores)
    const auto mask = hn::RebindMask(di, is_max);
    hn::StoreU(hn::Compress(IotaFrom(di, i), mask), di, found + count);
    count += static_cast<int>(hn::CountTrue(di, mask));
  };
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  if (n < lanes) {
    const hn::CappedTag<float, 1> d1;
    for (int i = 0; i < n; ++i) block(d1, i, hn::FirstN(d1, 1));
    return count;
  }
  int i = 0;
  for (; i + lanes <= n; i += lanes) block(d, i, hn::FirstN(d, lanes));
  if (i < n) block(d, n - lanes, hn::Not(hn::FirstN(d, i - (n - lanes))));
  return count;
}

// score[i] = the smaller eigenvalue of the structure tensor of (dx, dy) summed over the 3x3
// block around i, each sum in row then column order; returns the largest score (at least 0).
float MinEigenvalueRow(const float* const* dx, const float* const* dy, int n, float* score) {
  float best = 0;
  for_each_lane_block(0, n, [&](auto d, int i) {
    auto xx = hn::Zero(d), xy = xx, yy = xx;
    for (int j = 0; j < 3; ++j)
      for (int k = -1; k <= 1; ++k) {
        const auto gx = hn::LoadU(d, dx[j] + i + k), gy = hn::LoadU(d, dy[j] + i + k);
        xx = hn::Add(xx, hn::Mul(gx, gx));
        xy = hn::Add(xy, hn::Mul(gx, gy));
        yy = hn::Add(yy, hn::Mul(gy, gy));
      }
    const auto half = hn::Set(d, 0.5f);
    const auto half_difference = hn::Mul(half, hn::Sub(xx, yy));
    const auto s =
        hn::Sub(hn::Mul(half, hn::Add(xx, yy)),
                hn::Sqrt(hn::Add(hn::Mul(half_difference, half_difference), hn::Mul(xy, xy))));
    hn::StoreU(s, d, score + i);
    best = std::max(best, hn::GetLane(hn::MaxOfLanes(d, s)));
  });
  return best;
}

// trail_cue_row (map_kernels.hpp) on vectors: the interior pixels, then the two edge pixels on
// single lanes with their neighbour repeated.
void TrailCueRow(const float* grey, const float* above, const float* below, const float* square,
                 const std::uint8_t* bgr, const std::uint8_t* bins, int n, std::uint8_t* cues) {
  auto body = [&](auto d, int x, auto left, auto right) {
    const hn::Rebind<std::uint8_t, decltype(d)> d8;
    const hn::Rebind<std::int32_t, decltype(d)> di;
    auto level = [&](auto v) {  // log_level: the bounds at or below v, counted
      auto count = hn::Zero(di);
      for (const float bound : kLogLevelBounds)
        count = hn::Add(count, hn::IfThenElseZero(hn::RebindMask(di, hn::Ge(v, hn::Set(d, bound))),
                                                  hn::Set(di, 1)));
      return hn::DemoteTo(d8, count);
    };
    const auto g = hn::LoadU(d, grey + x), half = hn::Set(d, 0.5f);
    const auto variance = hn::Max(hn::Zero(d), hn::Sub(hn::LoadU(d, square + x), hn::Mul(g, g)));
    const auto dx = hn::Mul(half, hn::Sub(right, left));
    const auto dy = hn::Mul(half, hn::Sub(hn::LoadU(d, below + x), hn::LoadU(d, above + x)));
    hn::VFromD<decltype(d8)> b, gr, r;
    hn::LoadInterleaved3(d8, bgr + 3 * x, b, gr, r);
    hn::StoreInterleaved4(hn::LoadU(d8, bins + x), hn::ShiftRight<5>(hn::Max(hn::Max(b, gr), r)),
                          level(hn::Sqrt(variance)), level(hn::Add(hn::Abs(dx), hn::Abs(dy))), d8,
                          cues + 4 * x);
  };
  for_each_lane_block(1, n - 1, [&](auto d, int x) {
    body(d, x, hn::LoadU(d, grey + x - 1), hn::LoadU(d, grey + x + 1));
  });
  const hn::CappedTag<float, 1> d1;
  auto edge = [&](int x) {
    body(d1, x, hn::Set(d1, grey[std::max(0, x - 1)]), hn::Set(d1, grey[std::min(n - 1, x + 1)]));
  };
  if (n > 0) edge(0);
  if (n > 1) edge(n - 1);
}

// partial_dot's blocks (map_kernels.hpp): add(d, k, v) adds the products of elements k .. k +
// Lanes(d) to partials v .. v + Lanes(d). The partials live in memory, so every vector width adds
// the same products to the same partials in the same order.
template <class Add>
HWY_INLINE void ForEachPartialBlock(int n, const Add& add) {
  const hn::CappedTag<float, kPartialSums> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int k = 0; k < n; k += kPartialSums)
    for (int v = 0; v < kPartialSums; v += lanes) add(d, k + v, v);
}

void BilinearWindow(const float* top_left, std::ptrdiff_t stride, int side, const float* w,
                    float* out) {
  const hn::CappedTag<float, kPartialSums> d;
  const hn::RebindToSigned<decltype(d)> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto w00 = hn::Set(d, w[0]), w10 = hn::Set(d, w[1]), w01 = hn::Set(d, w[2]),
             w11 = hn::Set(d, w[3]);
  for (int j = 0; j < side; ++j) {
    const float* a = top_left + j * stride;
    const float* b = a + stride;
    for (int v = 0; v < kPartialSums; v += lanes) {
      const auto sample = hn::Add(
          hn::Add(hn::Mul(w00, hn::LoadU(d, a + v)), hn::Mul(w10, hn::LoadU(d, a + v + 1))),
          hn::Add(hn::Mul(w01, hn::LoadU(d, b + v)), hn::Mul(w11, hn::LoadU(d, b + v + 1))));
      const auto in_window = hn::RebindMask(d, hn::Lt(IotaFrom(di, v), hn::Set(di, side)));
      hn::Store(hn::IfThenElseZero(in_window, sample), d, out + j * kPartialSums + v);
    }
  }
}

float PartialDot(const float* a, const float* b, int n) {
  HWY_ALIGN float partials[kPartialSums] = {};
  ForEachPartialBlock(n, [&](auto d, int k, int v) {
    const auto product = hn::Mul(hn::LoadU(d, a + k), hn::LoadU(d, b + k));
    hn::Store(hn::Add(hn::Load(d, partials + v), product), d, partials + v);
  });
  float sum = 0;
  for (const float p : partials) sum += p;
  return sum;
}

void PartialMismatchDots(const float* t, const float* u, const float* dx, const float* dy, int n,
                         float& along_x, float& along_y) {
  HWY_ALIGN float px[kPartialSums] = {}, py[kPartialSums] = {};
  ForEachPartialBlock(n, [&](auto d, int k, int v) {
    const auto e = hn::Sub(hn::LoadU(d, t + k), hn::LoadU(d, u + k));
    hn::Store(hn::Add(hn::Load(d, px + v), hn::Mul(e, hn::LoadU(d, dx + k))), d, px + v);
    hn::Store(hn::Add(hn::Load(d, py + v), hn::Mul(e, hn::LoadU(d, dy + k))), d, py + v);
  });
  along_x = along_y = 0;
  for (int i = 0; i < kPartialSums; ++i) {
    along_x += px[i];
    along_y += py[i];
  }
}

// hsv_bin (map_kernels.hpp) of each pixel, with OpenCV's reciprocal tables (saturation: 255 / v,
// hue: 180 / (6 diff), both with kHsvShift fractional bits).
void HsvBinRow(const std::uint8_t* bgr, int n, const std::int32_t* saturation_table,
               const std::int32_t* hue_table, int hue_bins, int saturation_bins,
               std::uint8_t* bins) {
  for_each_lane_block(0, n, [&](auto d, int x) {
    const hn::Rebind<std::uint8_t, decltype(d)> d8;
    const hn::Rebind<std::int32_t, decltype(d)> di;
    hn::VFromD<decltype(d8)> b8, g8, r8;
    hn::LoadInterleaved3(d8, bgr + 3 * x, b8, g8, r8);
    const auto b = hn::PromoteTo(di, b8), g = hn::PromoteTo(di, g8), r = hn::PromoteTo(di, r8);
    const auto v = hn::Max(hn::Max(b, g), r), diff = hn::Sub(v, hn::Min(hn::Min(b, g), r));
    const auto half = hn::Set(di, 1 << (kHsvShift - 1));
    auto fixed = [&](auto a, auto reciprocal) {  // (a * reciprocal + half) >> kHsvShift
      return hn::ShiftRight<kHsvShift>(hn::Add(hn::Mul(a, reciprocal), half));
    };
    const auto s = fixed(diff, hn::GatherIndex(di, saturation_table, v));
    // The hue's sector: v == r first, then v == g, else b.
    const auto raw =
        hn::IfThenElse(hn::Eq(v, r), hn::Sub(g, b),
                       hn::IfThenElse(hn::Eq(v, g), hn::Add(hn::Sub(b, r), hn::Add(diff, diff)),
                                      hn::Add(hn::Sub(r, g), hn::ShiftLeft<2>(diff))));
    auto h = fixed(raw, hn::GatherIndex(di, hue_table, diff));
    h = hn::IfThenElse(hn::Lt(h, hn::Zero(di)), hn::Add(h, hn::Set(di, 180)), h);
    // h hue_bins / 180 by a float division: exact, as the quotient of integers below 2^24 lies
    // at least 1/180 from the next integer.
    const auto hue = hn::Min(
        hn::Set(di, hue_bins - 1),
        hn::ConvertTo(di, hn::Floor(hn::Div(hn::ConvertTo(d, hn::Mul(h, hn::Set(di, hue_bins))),
                                            hn::Set(d, 180.0f)))));
    const auto bin = hn::Add(hn::Mul(hue, hn::Set(di, saturation_bins)),
                             hn::ShiftRight<8>(hn::Mul(s, hn::Set(di, saturation_bins))));
    hn::StoreU(hn::DemoteTo(d8, bin), d8, bins + x);
  });
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trailswarm::kernels {

HWY_EXPORT(MaxChannelSum);
HWY_EXPORT(GreyAndSquare);
HWY_EXPORT(IttiChannels);
HWY_EXPORT(CentreSurround);
HWY_EXPORT(MinMaxRow);
HWY_EXPORT(RectangleMax);
HWY_EXPORT(ColumnSums);
HWY_EXPORT(WindowMeansRow);
HWY_EXPORT(RescaleRow);
HWY_EXPORT(AccumulateScaledRow);
HWY_EXPORT(Clamp01Row);
HWY_EXPORT(ScaleRow);
HWY_EXPORT(AverageRow);
HWY_EXPORT(MinEigenvalueRow);
HWY_EXPORT(TrailCueRow);
HWY_EXPORT(LocalMaximaRow);
HWY_EXPORT(HsvBinRow);
HWY_EXPORT(BilinearWindow);
HWY_EXPORT(PartialDot);
HWY_EXPORT(PartialMismatchDots);

namespace {
struct HsvTables {
  alignas(64) std::int32_t saturation[256] = {}, hue[256] = {};
  HsvTables() {
    for (int i = 1; i < 256; ++i) {
      saturation[i] = static_cast<std::int32_t>(std::lrint((255 << kHsvShift) / (1.0 * i)));
      hue[i] = static_cast<std::int32_t>(std::lrint((180 << kHsvShift) / (6.0 * i)));
    }
  }
};
const HsvTables kHsvTables;
}  // namespace

static_assert(HWY_MAX_BYTES / sizeof(std::int32_t) <= kMaximaSlack);

int local_maxima_row(const float* above, const float* row, const float* below, int n,
                     float threshold, bool strict_before, std::int32_t* found) {
  return HWY_DYNAMIC_DISPATCH(LocalMaximaRow)(above, row, below, n, threshold, strict_before,
                                              found);
}

void bilinear_window(const float* top_left, std::ptrdiff_t stride, int side, const float w[4],
                     float* out) {
  HWY_DYNAMIC_DISPATCH(BilinearWindow)(top_left, stride, side, w, out);
}

float partial_dot(const float* a, const float* b, int n) {
  return HWY_DYNAMIC_DISPATCH(PartialDot)(a, b, n);
}

void partial_mismatch_dots(const float* t, const float* u, const float* dx, const float* dy, int n,
                           float& along_x, float& along_y) {
  HWY_DYNAMIC_DISPATCH(PartialMismatchDots)(t, u, dx, dy, n, along_x, along_y);
}

int hsv_bin(const std::uint8_t* bgr, int hue_bins, int saturation_bins) {
  constexpr int half = 1 << (kHsvShift - 1);
  const int b = bgr[0], g = bgr[1], r = bgr[2];
  const int v = std::max({b, g, r}), diff = v - std::min({b, g, r});
  const int s = (diff * kHsvTables.saturation[v] + half) >> kHsvShift;
  int h = v == r ? g - b : v == g ? b - r + 2 * diff : r - g + 4 * diff;
  h = (h * kHsvTables.hue[diff] + half) >> kHsvShift;
  if (h < 0) h += 180;
  const int hue = std::min(hue_bins - 1, h * hue_bins / 180);
  return hue * saturation_bins + s * saturation_bins / 256;
}

void hsv_bin_row(const std::uint8_t* bgr, int n, int hue_bins, int saturation_bins,
                 std::uint8_t* bins) {
  HWY_DYNAMIC_DISPATCH(HsvBinRow)
  (bgr, n, kHsvTables.saturation, kHsvTables.hue, hue_bins, saturation_bins, bins);
}

int max_channel_sum(const std::uint8_t* bgr, int n) {
  return HWY_DYNAMIC_DISPATCH(MaxChannelSum)(bgr, n);
}

void grey_and_square(const std::uint8_t* bgr, int n, float* grey, float* square) {
  HWY_DYNAMIC_DISPATCH(GreyAndSquare)(bgr, n, grey, square);
}

void itti_channels(const std::uint8_t* bgr, int n, float colour_floor, float* intensity, float* rg,
                   float* by) {
  HWY_DYNAMIC_DISPATCH(IttiChannels)(bgr, n, colour_floor, intensity, rg, by);
}

void centre_surround(const float* centre, const float* surround, float sign, float* out, int n,
                     float& lo, float& hi) {
  HWY_DYNAMIC_DISPATCH(CentreSurround)(centre, surround, sign, out, n, &lo, &hi);
}

void minmax_normalise(MapSpan map) {
  float lo = map.at(0, 0), hi = lo;
  for (int y = 0; y < map.height; ++y)
    HWY_DYNAMIC_DISPATCH(MinMaxRow)(map.row(y), map.width, &lo, &hi);
  rescale_to_unit(map, lo, hi);
}

void rescale_to_unit(MapSpan map, float lo, float hi) {
  // Maps are O(1); a smaller spread is rounding noise (pyrDown of a constant is not exactly
  // constant), which must not be blown up to a full-range map.
  constexpr float kNoiseRange = 1e-5f;
  const float range = hi - lo;
  for (int y = 0; y < map.height; ++y)
    HWY_DYNAMIC_DISPATCH(RescaleRow)(map.row(y), map.width, lo, range, !(range > kNoiseRange));
}

float rectangle_max(MapView map, int x0, int x1, int y0, int y1) {
  return HWY_DYNAMIC_DISPATCH(RectangleMax)(map.row(y0) + x0, map.stride, x1 - x0 + 1, y1 - y0 + 1);
}

void window_means(MapView map, int y0, int y1, int half_width, float* column_sums, float* out) {
  HWY_DYNAMIC_DISPATCH(ColumnSums)(map.row(y0), map.stride, map.width, y1 - y0 + 1, column_sums);
  HWY_DYNAMIC_DISPATCH(WindowMeansRow)(column_sums, map.width, half_width, y1 - y0 + 1, out);
}

float itti_weight(MapView map, float threshold) {
  // A plateau counts once: strictly above the neighbours before it in raster order, at least
  // equal to those after it. Interior pixels are tested by the SIMD row kernel, a chunk of
  // columns at a time; border pixels here.
  auto border_maximum = [&](int x, int y) {
    const float v = map.at(x, y);
    if (!(v > threshold)) return false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((!dx && !dy) || !map.contains(x + dx, y + dy)) continue;
        const float n = map.at(x + dx, y + dy);
        const bool before = dy < 0 || (dy == 0 && dx < 0);
        if (before ? n >= v : n > v) return false;
      }
    return true;
  };
  constexpr int kChunk = 256;
  std::int32_t found[kChunk + kMaximaSlack];
  int gx = 0, gy = 0;
  float global = -1;
  double sum = 0;
  int count = 0;
  auto add = [&](int x, int y) {  // in raster order, so the sum is the same on every target
    const float v = map.at(x, y);
    sum += v;
    ++count;
    if (v > global) {
      global = v;
      gx = x;
      gy = y;
    }
  };
  for (int y = 0; y < map.height; ++y) {
    const bool interior_row = y > 0 && y < map.height - 1;
    if (!interior_row || map.width < 3) {
      for (int x = 0; x < map.width; ++x)
        if (border_maximum(x, y)) add(x, y);
      continue;
    }
    if (border_maximum(0, y)) add(0, y);
    for (int x0 = 1; x0 < map.width - 1; x0 += kChunk) {
      const int n = std::min(kChunk, map.width - 1 - x0);
      const int maxima = local_maxima_row(map.row(y - 1) + x0, map.row(y) + x0, map.row(y + 1) + x0,
                                          n, threshold, true, found);
      for (int k = 0; k < maxima; ++k) add(x0 + found[k], y);
    }
    if (border_maximum(map.width - 1, y)) add(map.width - 1, y);
  }
  if (count <= 1) return 1.0f;
  const double mean_others = (sum - map.at(gx, gy)) / (count - 1);
  return static_cast<float>((1.0 - mean_others) * (1.0 - mean_others));
}

void accumulate_scaled(MapView src, float weight, MapSpan dst) {
  for (int y = 0; y < src.height; ++y)
    HWY_DYNAMIC_DISPATCH(AccumulateScaledRow)(src.row(y), weight, dst.row(y), src.width);
}

void clamp01(MapView in, MapSpan out) {
  for (int y = 0; y < in.height; ++y)
    HWY_DYNAMIC_DISPATCH(Clamp01Row)(in.row(y), out.row(y), in.width);
}

void scale(MapView in, float a, MapSpan out) {
  for (int y = 0; y < in.height; ++y)
    HWY_DYNAMIC_DISPATCH(ScaleRow)(in.row(y), a, out.row(y), in.width);
}

void average(MapView a, MapView b, MapSpan out) {
  for (int y = 0; y < a.height; ++y)
    HWY_DYNAMIC_DISPATCH(AverageRow)(a.row(y), b.row(y), out.row(y), a.width);
}

float min_eigenvalue_row(const float* const dx[3], const float* const dy[3], int n, float* score) {
  return HWY_DYNAMIC_DISPATCH(MinEigenvalueRow)(dx, dy, n, score);
}

void trail_cue_row(const float* grey, const float* above, const float* below, const float* square,
                   const std::uint8_t* bgr, const std::uint8_t* bins, int n, std::uint8_t* cues) {
  HWY_DYNAMIC_DISPATCH(TrailCueRow)(grey, above, below, square, bgr, bins, n, cues);
}

void lookup(const std::uint8_t* index, const float* table, float* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = table[index[i]];
}

}  // namespace trailswarm::kernels
#endif  // HWY_ONCE
