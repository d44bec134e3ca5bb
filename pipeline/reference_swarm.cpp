#include "pipeline/reference_swarm.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "kernels/receptive_field.hpp"

namespace trailswarm {
namespace {

struct Pixel {
  int x, y;
  bool operator==(const Pixel&) const = default;
};

// Receptive-field pixels 1..12 at unit step (spec 4.4) and the fields R1..R5.
const Pixel kOffsets[12] = {{-1, 0},  {-1, -1}, {0, -1}, {1, -1}, {1, 0},  {-2, 0},
                            {-2, -2}, {0, -2},  {2, -2}, {2, 0},  {-3, 0}, {3, 0}};
const std::vector<std::vector<int>> kFields = {{1, 6, 11}, {2, 7}, {3, 8}, {4, 9}, {5, 10, 12}};

bool inside(MapView map, Pixel p) {
  return p.x >= 0 && p.x < map.width && p.y >= 0 && p.y < map.height;
}

// C^m(R_a) or P^m(R_a): mean over the field's pixels inside the map, 0 if none is.
float field_mean(MapView map, Pixel at, int step, int action /* 1..5 */) {
  float sum = 0;
  int count = 0;
  for (int pixel : kFields[action - 1]) {
    const Pixel p{at.x + step * kOffsets[pixel - 1].x, at.y + step * kOffsets[pixel - 1].y};
    if (inside(map, p)) {
      sum += map.at(p.x, p.y);
      count += 1;
    }
  }
  if (count == 0) return 0;
  return sum / static_cast<float>(count);
}

}  // namespace

void reference_swarm(const Config& config, const SwarmFrame& frame,
                     std::array<MapSpan, 2> pheromone) {
  const int w = frame.conspicuity[0].width, h = frame.conspicuity[0].height;
  const SwarmPlan plan(config, w, h);
  const SwarmPlan::Band band = plan.band(w, frame);

  for (int round = 0; round < plan.rounds; ++round) {
    for (Feature feature : {Feature::kIntensity, Feature::kColour}) {
      const int m = static_cast<int>(feature);
      const MapView C = frame.conspicuity[m];
      const MapView P = pheromone[m];
      RngStream rng(plan.seed, frame.frame_index, feature, static_cast<std::uint32_t>(round));

      // Creation (4.3): row near the bottom, column by rejection sampling on Eq. 3.
      const int z = rng.below(plan.creation_rows + 1);
      const float rho = plan.rho(2 * round + m);
      int k = 0, r = -1;
      for (int attempt = 1;; ++attempt) {
        const float z1 = rng.uniform();
        const float z2 = rng.uniform();
        k = band.first +
            std::min(static_cast<int>(z2 * static_cast<float>(band.width)), band.width - 1);
        r = SwarmPlan::creation_row(frame, h, k, z);  // z rows above the column's bottom
        if (r < 0) {                                  // the vehicle fills the column
          if (attempt >= plan.max_rejections) break;
          continue;
        }
        const int x0 = std::max(0, k - plan.window_half_width),
                  x1 = std::min(w - 1, k + plan.window_half_width);
        const int y0 = std::max(0, r - plan.window_height), y1 = std::min(h - 1, r);
        float sum = 0, u = 0;
        for (int x = x0; x <= x1; ++x) {  // Eq. 1 summed column by column
          float column = 0;
          for (int y = y0; y <= y1; ++y) {
            column += C.at(x, y);
            u = std::max(u, P.at(x, y));
          }
          sum += column;
        }
        const float v = sum / static_cast<float>((x1 - x0 + 1) * (y1 - y0 + 1));
        if (z1 < rho * u + (1 - rho) * v) break;
        if (attempt >= plan.max_rejections) break;  // take the last candidate
      }
      if (r < 0) continue;  // no free column drawn: no p-ant

      // Iterations (4.4-4.6).
      Pixel at{k, r};
      std::vector<Pixel> path = {at};
      std::vector<std::pair<int, int>> spans;  // per path pixel: its row's [x - dL, x + dR]
      float visited_conspicuity = C.at(at.x, at.y);
      float visited_appearance = frame.backprojection.at(at.x, at.y);
      int previous = 3;  // "up" at creation
      float gamma = plan.gamma0;
      for (int iteration = 0; iteration < plan.iterations; ++iteration) {
        const float c_bar = visited_conspicuity / static_cast<float>(path.size());
        const float b_bar = visited_appearance / static_cast<float>(path.size());
        const kernels::CentreBounds bounds =
            kernels::centre_bounds(plan.centre_boundary, plan.centre_threshold, c_bar, b_bar);
        const MapView boundary_map = bounds.on_appearance ? frame.backprojection : C;
        auto outside = [&](int x) {
          if (x < 0 || x >= w) return true;
          const float v = boundary_map.at(x, at.y);
          return v < bounds.lo || v > bounds.hi;
        };
        // centre: distances to the trail hypothesis' boundaries on this row
        int dL = plan.centre_max_scan, dR = plan.centre_max_scan;
        for (int d = 1; d <= plan.centre_max_scan; ++d) {
          if (outside(at.x - d)) {
            dL = d - 1;
            break;
          }
        }
        for (int d = 1; d <= plan.centre_max_scan; ++d) {
          if (outside(at.x + d)) {
            dR = d - 1;
            break;
          }
        }
        spans.emplace_back(at.x - dL, at.x + dR);
        int chosen = 1;
        float best = -INFINITY;
        for (int a = 1; a <= 5; ++a) {
          const float q = rng.uniform();
          const int dx = kOffsets[a - 1].x;
          const float greedy = field_mean(C, at, plan.field_step, a);
          const float track = 1.0f - std::fabs(field_mean(C, at, plan.field_step, a) - c_bar);
          float centre = 1.0f - static_cast<float>(std::abs((dL + dx) - (dR - dx))) /
                                    static_cast<float>(dL + dR + 1);
          centre = std::clamp(centre, 0.0f, 1.0f);
          const float ahead = (a == 3) ? 1.0f : (a == 2 || a == 4) ? 0.5f : 0.0f;
          const float commit = 1.0f - static_cast<float>(std::abs(a - previous)) / 4.0f;
          const float utility =
              plan.alpha_greedy * greedy + plan.alpha_track * track + plan.alpha_centre * centre +
              plan.alpha_ahead * ahead + plan.alpha_commit * commit +
              plan.alpha_appearance * field_mean(frame.backprojection, at, plan.field_step, a) +
              field_mean(P, at, plan.field_step, a) + gamma * q;
          if (utility > best) {  // ties keep the lowest action
            best = utility;
            chosen = a;
          }
        }
        const bool loops = (chosen == 1 && previous == 5) || (chosen == 5 && previous == 1);
        if (loops) chosen = 1 + rng.below(5);
        const Pixel next{at.x + kOffsets[chosen - 1].x, at.y + kOffsets[chosen - 1].y};
        if (!inside(C, next)) break;  // leaving the map ends the walk
        at = next;
        path.push_back(at);
        visited_conspicuity += C.at(at.x, at.y);
        visited_appearance += frame.backprojection.at(at.x, at.y);
        previous = chosen;
        gamma *= plan.gamma_decay;
      }

      // Deposition (4.7) over the distinct visited pixels V, in first-visit order (or their
      // rows' trail hypotheses: the last pixel's boundaries were not scanned, it gets its own).
      std::vector<Pixel> distinct;
      std::vector<bool> seen(static_cast<std::size_t>(w) * h);
      auto add = [&](Pixel p) {
        if (seen[static_cast<std::size_t>(p.y) * w + p.x]) return;
        seen[static_cast<std::size_t>(p.y) * w + p.x] = true;
        distinct.push_back(p);
      };
      for (std::size_t i = 0; i < path.size(); ++i) {
        if (plan.deposit == DepositSpan::kPath || i >= spans.size()) {
          add(path[i]);
          continue;
        }
        for (int x = spans[i].first; x <= spans[i].second; ++x) add({x, path[i].y});
      }
      float trail_probability = 0;
      for (const Pixel& p : distinct) trail_probability += frame.backprojection.at(p.x, p.y);
      trail_probability /= static_cast<float>(distinct.size());
      const float epsilon = plan.epsilon0 + plan.beta * trail_probability;
      for (const Pixel& p : distinct) {
        pheromone[m].at(p.x, p.y) = std::min(1.0f, pheromone[m].at(p.x, p.y) + epsilon);
        pheromone[1 - m].at(p.x, p.y) =
            std::min(1.0f, pheromone[1 - m].at(p.x, p.y) + plan.upsilon * epsilon);
      }
    }
  }
}

}  // namespace trailswarm
