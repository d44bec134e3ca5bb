#include "kernels/trail_kernels.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace trailswarm::kernels {

void row_prefix_sums(MapView in, float* out) {
  const int w = in.width;
  for (int y = 0; y < in.height; ++y) {
    const float* row = in.row(y);
    float* prefix = out + static_cast<std::ptrdiff_t>(y) * (w + 1);
    float sum = 0;
    prefix[0] = 0;
    for (int x = 0; x < w; ++x) prefix[x + 1] = sum += row[x];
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
