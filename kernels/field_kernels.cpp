#include "kernels/field_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace trailswarm::kernels {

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
  for (int y = 0; y < h; ++y) {  // rows
    const float* src = in.row(y);
    float* dst = scratch.row(y);
    for (int x = 0; x < w; ++x) {
      const int lo = std::max(-radius, -x), hi = std::min(radius, w - 1 - x);
      float acc = 0;
      for (int i = lo; i <= hi; ++i) acc += taps[i + radius] * src[x + i];
      dst[x] = acc;
    }
  }
  for (int y = 0; y < h; ++y) {  // columns, accumulated row-wise for locality
    float* dst = out.row(y);
    std::fill(dst, dst + w, 0.0f);
    const int lo = std::max(-radius, -y), hi = std::min(radius, h - 1 - y);
    for (int i = lo; i <= hi; ++i) {
      const float t = taps[i + radius];
      const float* src = scratch.row(y + i);
      for (int x = 0; x < w; ++x) dst[x] += t * src[x];
    }
  }
}

void euler_step(MapSpan u, MapView excitation, MapView inhibition, MapView s,
                const EulerCoefficients& k) {
  for (int y = 0; y < u.height; ++y) {
    float* pu = u.row(y);
    const float* pe = excitation.row(y);
    const float* pi = inhibition.row(y);
    const float* ps = s.row(y);
    for (int x = 0; x < u.width; ++x) {
      const float lateral = k.coupling * (k.gain_excitation * pe[x] - k.gain_inhibition * pi[x]);
      pu[x] += k.dt * (-pu[x] + lateral + k.input_gain * ps[x] + k.resting_level);
    }
  }
}

}  // namespace trailswarm::kernels
