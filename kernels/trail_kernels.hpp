// Kernels of the trail model (pipeline/trail_model.hpp): the per-pixel cues of a frame, the row
// prefix sums that make a shape's score a few look-ups per row, and the row-by-row edge
// refinement. In a fixed order, so every build and target computes the same floats.
#pragma once

#include <cstdint>

#include "core/map.hpp"

namespace trailswarm::kernels {

// Log-scaled level 0..7 of a non-negative magnitude (a standard deviation or gradient, grey
// levels): floor(4/3 log2(1 + v)), so the levels start at v = 0, 0.68, 1.8, 3.8, 7, 12, 22, 37.
// The bounds increase, so the level is the number of bounds at or below v: counted without a
// branch (a loop that stops at the first bound above v mispredicts on textured images).
inline constexpr float kLogLevelBounds[7] = {0.68f, 1.83f, 3.76f, 7.0f, 12.45f, 21.63f, 37.05f};
inline int log_level(float v) {
  int level = 0;
  for (const float bound : kLogLevelBounds) level += v >= bound;
  return level;
}

// out[y * (w + 1) + x] = the sum of in(0..x-1, y): w + 1 entries per row.
void row_prefix_sums(MapView in, float* out);

// The sum of a row over the continuous span [l, r) (clipped to [0, w]; pixel x covers
// [x, x + 1)), from its prefix row: linear between the prefix entries, so it moves smoothly
// with the edges.
inline float span_sum(const float* prefix, int w, float l, float r) {
  auto at = [&](float u) {
    if (u <= 0) return prefix[0];
    if (u >= static_cast<float>(w)) return prefix[w];
    const int i = static_cast<int>(u);
    return prefix[i] + (u - static_cast<float>(i)) * (prefix[i + 1] - prefix[i]);
  };
  return r > l ? at(r) - at(l) : 0.0f;
}

// A trail hypothesis in map coordinates (pixel x covers [x, x + 1); the map's bottom edge is
// y = h). At height t in [0, 1] (0 at the bottom edge, 1 at the apex row apex_y) its centre is
// lerp(bottom_x, apex_x, t) + 4 bend t (1 - t) and its half-width lerp(bottom_half_width,
// apex_half_width, t), lerp(a, b, t) = a + (b - a) t.
struct TrailShape {
  float bottom_x = 0, bottom_half_width = 0, apex_x = 0, apex_y = 0, apex_half_width = 0, bend = 0;
};

// The shape's centre and half-width at row y of a map h rows high (the row's centre is y + 0.5).
struct RowSpan {
  float centre, half_width;
};
inline RowSpan row_span(const TrailShape& s, int h, int y) {
  const float t =
      (static_cast<float>(h) - (static_cast<float>(y) + 0.5f)) / (static_cast<float>(h) - s.apex_y);
  return {s.bottom_x + (s.apex_x - s.bottom_x) * t + 4 * s.bend * t * (1 - t),
          s.bottom_half_width + (s.apex_half_width - s.bottom_half_width) * t};
}

// The shape's score: the sum over rows y in [top, h), in row order, of span_sum(prefix row y, w,
// centre - half, centre + half) with row_span's centre and half, prefix as row_prefix_sums
// writes it (each row's entry 0 is 0). Dispatched (a vector of rows at a time, two gathers per
// edge), bit for bit the plain loop on every target.
float shape_sum(const float* prefix, int w, int h, int top, const TrailShape& s);

// Row-by-row refinement of one edge of a trail (dynamic programming over rows): each of the n
// rows (prefix rows `prefix` + k (w + 1), k < n) moves its edge initial[k] by an integer offset
// in [-radius, radius]; the offsets of neighbouring rows differ by at most `max_step`, each
// step costing step_cost per pixel and each pixel of offset offset_cost. The edge of row k is
// worth sign * prefix sum at it (sign +1 for a right edge, -1 for a left one: the span between
// the edges then sums the evidence). Writes the best edges to `refined`. scratch: at least
// n (2 radius + 1) floats and as many ints.
void refine_edge(const float* prefix, int w, int n, const float* initial, int radius, int max_step,
                 float step_cost, float offset_cost, float sign, float* value_scratch,
                 int* choice_scratch, float* refined);

}  // namespace trailswarm::kernels
