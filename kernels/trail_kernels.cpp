// Highway kernels of the trail model; see map_kernels.cpp for the dispatch pattern. The plain
// loops (prefix sums, edge refinement) are compiled once, after the targets.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/trail_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/lanes-inl.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "kernels/trail_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// shape_sum a vector of rows at a time: each lane computes its row's span (row_span) and
// span_sum with the scalar expressions' operations in their order; the rows' sums are then added
// in row order.
float ShapeSum(const float* prefix, int w, int h, int top, const TrailShape& s) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const float fh = static_cast<float>(h);
  const auto height = hn::Set(d, fh - s.apex_y);
  const auto centre_step = hn::Set(d, s.apex_x - s.bottom_x);
  const auto half_step = hn::Set(d, s.apex_half_width - s.bottom_half_width);
  const auto bend = hn::Set(d, 4 * s.bend), one = hn::Set(d, 1.0f);
  const auto width = hn::Set(d, static_cast<float>(w));
  float rows[HWY_MAX_BYTES / sizeof(float)];
  float total = 0;
  for (int first = top; first < h; first += lanes) {
    const auto y = IotaFrom(di, first);
    // Lanes past the last row read the last row's prefix, and are not added.
    const auto base = hn::Mul(hn::Min(y, hn::Set(di, h - 1)), hn::Set(di, w + 1));
    const auto t =
        hn::Div(hn::Sub(hn::Set(d, fh), hn::Add(hn::ConvertTo(d, y), hn::Set(d, 0.5f))), height);
    const auto centre = hn::Add(hn::Add(hn::Set(d, s.bottom_x), hn::Mul(centre_step, t)),
                                hn::Mul(hn::Mul(bend, t), hn::Sub(one, t)));
    const auto half = hn::Add(hn::Set(d, s.bottom_half_width), hn::Mul(half_step, t));
    const auto l = hn::Sub(centre, half), r = hn::Add(centre, half);
    // span_sum's look-up at u: prefix[0] at or below 0, which is 0, as the interpolation at
    // u = 0 gives (0 + 0 (p[1] - p[0])); prefix[w] at or beyond w, the entry above pixel w - 1.
    auto at = [&](auto u) {
      u = hn::Max(u, hn::Zero(d));
      const auto i = hn::Min(hn::ConvertTo(di, u), hn::Set(di, w - 1));
      const auto below = hn::GatherIndex(d, prefix, hn::Add(base, i));
      const auto above = hn::GatherIndex(d, prefix, hn::Add(base, hn::Add(i, hn::Set(di, 1))));
      const auto v =
          hn::Add(below, hn::Mul(hn::Sub(u, hn::ConvertTo(d, i)), hn::Sub(above, below)));
      return hn::IfThenElse(hn::Ge(u, width), above, v);
    };
    hn::StoreU(hn::IfThenElse(hn::Gt(r, l), hn::Sub(at(r), at(l)), hn::Zero(d)), d, rows);
    const int n = std::min(lanes, h - first);
    for (int k = 0; k < n; ++k) total += rows[k];
  }
  return total;
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trailswarm::kernels {

HWY_EXPORT(ShapeSum);

float shape_sum(const float* prefix, int w, int h, int top, const TrailShape& s) {
  return HWY_DYNAMIC_DISPATCH(ShapeSum)(prefix, w, h, top, s);
}

void row_prefix_sums(MapView in, float* out) {
  const int w = in.width;
  // Four rows side by side: each row's sums are one chain of dependent adds, and four chains
  // keep the adder busy where one waits on each add's latency.
  constexpr int kRows = 4;
  for (int first = 0; first < in.height; first += kRows) {
    const int rows = std::min(kRows, in.height - first);
    const float* row[kRows];
    float* prefix[kRows];
    float sum[kRows] = {};
    for (int k = 0; k < kRows; ++k) {
      const int y = first + std::min(k, rows - 1);  // past the last row: the last row again
      row[k] = in.row(y);
      prefix[k] = out + static_cast<std::ptrdiff_t>(y) * (w + 1);
      prefix[k][0] = 0;
    }
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < kRows; ++k) prefix[k][x + 1] = sum[k] += row[k][x];
  }
}

void refine_edge(const float* prefix, int w, int n, const float* initial, int radius, int max_step,
                 float step_cost, float offset_cost, float sign, float* value_scratch,
                 int* choice_scratch, float* refined) {
  if (n <= 0) return;
  const int states = 2 * radius + 1;
  auto gain = [&](int k, int state) {
    const float edge = initial[k] + static_cast<float>(state - radius);
    const float* row = prefix + static_cast<std::ptrdiff_t>(k) * (w + 1);
    return sign * span_sum(row, w, 0, edge) -
           offset_cost * static_cast<float>(std::abs(state - radius));
  };
  // value[k][s]: the best total of rows 0..k with row k in state s; choice: its predecessor.
  for (int s = 0; s < states; ++s) value_scratch[s] = gain(0, s);
  for (int k = 1; k < n; ++k) {
    const float* previous = value_scratch + static_cast<std::ptrdiff_t>(k - 1) * states;
    float* value = value_scratch + static_cast<std::ptrdiff_t>(k) * states;
    int* choice = choice_scratch + static_cast<std::ptrdiff_t>(k) * states;
    for (int s = 0; s < states; ++s) {
      float best = -std::numeric_limits<float>::infinity();
      int from = s;
      for (int p = std::max(0, s - max_step); p <= std::min(states - 1, s + max_step); ++p) {
        const float v = previous[p] - step_cost * static_cast<float>(std::abs(p - s));
        if (v > best) {  // ties: the lowest state
          best = v;
          from = p;
        }
      }
      value[s] = best + gain(k, s);
      choice[s] = from;
    }
  }
  const float* last = value_scratch + static_cast<std::ptrdiff_t>(n - 1) * states;
  int state = static_cast<int>(std::max_element(last, last + states) - last);
  for (int k = n - 1; k >= 0; --k) {
    refined[k] = initial[k] + static_cast<float>(state - radius);
    if (k > 0) state = choice_scratch[static_cast<std::ptrdiff_t>(k) * states + state];
  }
}

}  // namespace trailswarm::kernels
#endif  // HWY_ONCE
