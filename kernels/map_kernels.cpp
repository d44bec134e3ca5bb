#include "kernels/map_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace trailswarm::kernels {

int max_channel_sum(const std::uint8_t* bgr, int n) {
  int best = 0;
  for (int i = 0; i < n; ++i) best = std::max(best, bgr[3 * i] + bgr[3 * i + 1] + bgr[3 * i + 2]);
  return best;
}

void itti_channels(const std::uint8_t* bgr, int n, float colour_floor, float* intensity, float* rg,
                   float* by) {
  constexpr float kInv255 = 1.0f / 255.0f;
  for (int i = 0; i < n; ++i) {
    const float b = bgr[3 * i] * kInv255, g = bgr[3 * i + 1] * kInv255,
                r = bgr[3 * i + 2] * kInv255;
    const float I = (r + g + b) / 3.0f;
    intensity[i] = I;
    if (I > colour_floor) {
      const float rn = r / I, gn = g / I, bn = b / I;
      const float R = std::max(0.0f, rn - (gn + bn) / 2);
      const float G = std::max(0.0f, gn - (rn + bn) / 2);
      const float B = std::max(0.0f, bn - (rn + gn) / 2);
      const float Y = std::max(0.0f, (rn + gn) / 2 - std::fabs(rn - gn) / 2 - bn);
      rg[i] = R - G;
      by[i] = B - Y;
    } else {
      rg[i] = 0;
      by[i] = 0;
    }
  }
}

void centre_surround(const float* centre, const float* surround, float sign, float* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = std::fabs(centre[i] + sign * surround[i]);
}

void minmax_normalise(MapSpan map) {
  float lo = map.at(0, 0), hi = lo;
  for (int y = 0; y < map.height; ++y) {
    const float* row = map.row(y);
    for (int x = 0; x < map.width; ++x) {
      lo = std::min(lo, row[x]);
      hi = std::max(hi, row[x]);
    }
  }
  // Maps are O(1); a smaller spread is rounding noise (pyrDown of a constant is not exactly
  // constant), which must not be blown up to a full-range map.
  constexpr float kNoiseRange = 1e-5f;
  const float range = hi - lo;
  for (int y = 0; y < map.height; ++y) {
    float* row = map.row(y);
    for (int x = 0; x < map.width; ++x) row[x] = range > kNoiseRange ? (row[x] - lo) / range : 0.0f;
  }
}

float itti_weight(MapView map, float threshold) {
  int gx = 0, gy = 0;
  float global = -1;
  double sum = 0;
  int count = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const float v = map.at(x, y);
      if (v <= threshold) continue;
      // A plateau counts once: strictly above the neighbours before it in raster order, at
      // least equal to those after it.
      bool is_max = true;
      for (int dy = -1; dy <= 1 && is_max; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((!dx && !dy) || !map.contains(x + dx, y + dy)) continue;
          const float n = map.at(x + dx, y + dy);
          const bool before = dy < 0 || (dy == 0 && dx < 0);
          if (before ? n >= v : n > v) {
            is_max = false;
            break;
          }
        }
      if (!is_max) continue;
      sum += v;
      ++count;
      if (v > global) {
        global = v;
        gx = x;
        gy = y;
      }
    }
  }
  if (count <= 1) return 1.0f;
  const double mean_others = (sum - map.at(gx, gy)) / (count - 1);
  return static_cast<float>((1.0 - mean_others) * (1.0 - mean_others));
}

void accumulate_scaled(MapView src, float weight, MapSpan dst) {
  for (int y = 0; y < src.height; ++y) {
    const float* s = src.row(y);
    float* d = dst.row(y);
    for (int x = 0; x < src.width; ++x) d[x] += weight * s[x];
  }
}

void clamp01(MapView in, MapSpan out) {
  for (int y = 0; y < in.height; ++y) {
    const float* s = in.row(y);
    float* d = out.row(y);
    for (int x = 0; x < in.width; ++x) d[x] = std::clamp(s[x], 0.0f, 1.0f);
  }
}

void scale(MapView in, float a, MapSpan out) {
  for (int y = 0; y < in.height; ++y) {
    const float* s = in.row(y);
    float* d = out.row(y);
    for (int x = 0; x < in.width; ++x) d[x] = a * s[x];
  }
}

void average(MapView a, MapView b, MapSpan out) {
  for (int y = 0; y < a.height; ++y) {
    const float* pa = a.row(y);
    const float* pb = b.row(y);
    float* d = out.row(y);
    for (int x = 0; x < a.width; ++x) d[x] = 0.5f * pa[x] + 0.5f * pb[x];
  }
}

void lookup(const std::uint8_t* index, const float* table, float* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = table[index[i]];
}

}  // namespace trailswarm::kernels
