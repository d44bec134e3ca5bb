// The p-ant's sensory geometry (spec 4.4, paper Fig. 2) and the creation windows (Eqs. 1-2).
// Shared by the production swarm and the plain reference so both read the same pixels in the
// same order; the arithmetic of each is spelled out in its own file.
#pragma once

#include <array>
#include <cmath>

#include <trailswarm/config.hpp>

#include "core/map.hpp"

namespace trailswarm::kernels {

inline constexpr int kActions = 5;  // 1 = left, 2 = up-left, 3 = up, 4 = up-right, 5 = right

struct Offset {
  int dx, dy;
};

// Pixels 1..12 of the receptive fields at unit step: 1-5 the neighbours not behind the p-ant,
// 6-10 two steps away in the same directions, 11-12 three steps left and right.
inline constexpr std::array<Offset, 12> kFieldPixel = {{{-1, 0},
                                                        {-1, -1},
                                                        {0, -1},
                                                        {1, -1},
                                                        {1, 0},
                                                        {-2, 0},
                                                        {-2, -2},
                                                        {0, -2},
                                                        {2, -2},
                                                        {2, 0},
                                                        {-3, 0},
                                                        {3, 0}}};

// Pixel indices (0-based) of R1..R5 = {1,6,11}, {2,7}, {3,8}, {4,9}, {5,10,12}; -1 pads.
inline constexpr std::array<std::array<int, 3>, kActions> kFieldMembers = {
    {{0, 5, 10}, {1, 6, -1}, {2, 7, -1}, {3, 8, -1}, {4, 9, 11}}};

// Where each action moves the p-ant (one pixel), and its lateral displacement.
inline constexpr std::array<Offset, kActions> kMove = {
    {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}}};

// Mean of the field's in-map pixels, summed in member order; 0 when all lie outside.
inline float field_mean(MapView map, int x, int y, int step, int action) {
  float sum = 0;
  int count = 0;
  for (int member : kFieldMembers[action]) {
    if (member < 0) break;
    const int px = x + step * kFieldPixel[member].dx, py = y + step * kFieldPixel[member].dy;
    if (map.contains(px, py)) {
      sum += map.at(px, py);
      ++count;
    }
  }
  return count ? sum / static_cast<float>(count) : 0.0f;
}

// Creation window of Eqs. 1-2 centred on column k: columns [k - half_width, k + half_width],
// rows [r - height, r], clipped to the map.
struct Window {
  int x0, x1, y0, y1;  // inclusive
};
inline Window creation_window(MapView map, int k, int r, int half_width, int height) {
  return {std::max(0, k - half_width), std::min(map.width - 1, k + half_width),
          std::max(0, r - height), std::min(map.height - 1, r)};
}

// v_k: mean over the window, summed column by column (each column top to bottom), so a table
// of column sums gives bit-identical values.
inline float column_sum(MapView map, int x, int y0, int y1) {
  float sum = 0;
  for (int y = y0; y <= y1; ++y) sum += map.at(x, y);
  return sum;
}
inline float window_mean(MapView map, Window w) {
  float sum = 0;
  for (int x = w.x0; x <= w.x1; ++x) sum += column_sum(map, x, w.y0, w.y1);
  return sum / static_cast<float>((w.x1 - w.x0 + 1) * (w.y1 - w.y0 + 1));
}

// For a p-ant whose 12 field pixels all lie inside the map: each field's pixel sum, in member
// order, so sum / (its 2 or 3 pixels) is field_mean (the divisions are left to the caller to do
// at once). No bounds checks.
inline bool fields_inside(MapView map, int x, int y, int step) {
  return x >= 3 * step && x < map.width - 3 * step && y >= 2 * step;
}
inline void interior_field_sums(MapView map, int x, int y, int step, float out[kActions]) {
  const float* row = map.row(y);
  const float* up1 = map.row(y - step);
  const float* up2 = map.row(y - 2 * step);
  const int s = step;
  out[0] = row[x - s] + row[x - 2 * s] + row[x - 3 * s];
  out[1] = up1[x - s] + up2[x - 2 * s];
  out[2] = up1[x] + up2[x];
  out[3] = up1[x + s] + up2[x + 2 * s];
  out[4] = row[x + s] + row[x + 2 * s] + row[x + 3 * s];
}

// The centre behaviour's boundary test on the p-ant's row (swarm.centre_boundary): a pixel lies
// outside the trail hypothesis when its value on C (or, for appearance, on B) is below lo or above
// hi. c_mean, b_mean: C and B averaged over the path so far; appearance falls back to drop while
// the path has no trail colour (b_mean 0: no model yet, or the base model).
struct CentreBounds {
  bool on_appearance;
  float lo, hi;
};
inline CentreBounds centre_bounds(CentreBoundary mode, float threshold, float c_mean,
                                  float b_mean) {
  if (mode == CentreBoundary::kContrast)
    return {false, c_mean - threshold * c_mean, c_mean + threshold * c_mean};
  if (mode == CentreBoundary::kAppearance && b_mean > 0)
    return {true, threshold * b_mean, INFINITY};
  return {false, threshold * c_mean, INFINITY};
}

}  // namespace trailswarm::kernels
