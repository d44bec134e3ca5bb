#include "pipeline/swarm.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/map_kernels.hpp"
#include "kernels/receptive_field.hpp"

namespace trailswarm {

using kernels::kActions;
using kernels::kMove;

SwarmPlan::SwarmPlan(const Config& config, int map_width, int map_height) {
  const SwarmConfig& s = config.swarm;
  rounds = s.rounds;
  iterations = s.iterations;
  batch_size = s.batch_size;
  creation_rows = static_cast<int>(std::floor(s.creation_rows * static_cast<float>(map_height)));
  window_half_width = static_cast<int>(std::lround(s.window_width * map_width / 2));
  window_height = static_cast<int>(std::lround(s.window_height * map_height));
  max_rejections = s.max_rejections;
  field_step = s.field_step;
  centre_max_scan = s.centre_max_scan;
  rho0 = s.rho0;
  const int creations = 2 * s.rounds;
  rho_step = creations > 1 ? (s.rho_final - s.rho0) / static_cast<float>(creations - 1) : 0.0f;
  alpha_greedy = s.alpha_greedy;
  alpha_track = s.alpha_track;
  alpha_centre = s.alpha_centre;
  alpha_ahead = s.alpha_ahead;
  alpha_commit = s.alpha_commit;
  gamma0 = s.gamma0;
  gamma_decay = s.gamma_decay;
  centre_threshold = s.centre_threshold;
  epsilon0 = s.epsilon0;
  beta = config.adaptive() ? s.beta : 0.0f;
  upsilon = s.upsilon;
  bootstrap = config.adaptive();
  band_initial = config.bootstrap.band_initial;
  band_growth = config.bootstrap.band_growth;
  seed = static_cast<std::uint64_t>(config.seed);
}

SwarmPlan::Band SwarmPlan::band(int map_width, std::uint32_t frame_index) const {
  if (!bootstrap) return {0, map_width};
  const double fraction =
      std::min(1.0, static_cast<double>(band_initial) +
                        static_cast<double>(band_growth) * static_cast<double>(frame_index));
  const int width = std::clamp(static_cast<int>(std::lround(fraction * map_width)), 1, map_width);
  return {(map_width - width) / 2, width};
}

Swarm::Swarm(const Config& config, int map_width, int map_height)
    : plan_(config, map_width, map_height), width_(map_width), height_(map_height) {
  const int lanes = plan_.batch_size;
  for (auto& table : creation_mean_)
    table.resize(static_cast<std::size_t>(plan_.creation_rows + 1) * map_width);
  column_sum_.resize(map_width);
  visit_stamp_.assign(static_cast<std::size_t>(map_width) * map_height, 0);
  x_.resize(lanes);
  y_.resize(lanes);
  prev_action_.resize(lanes);
  alive_.resize(lanes);
  path_sum_.resize(lanes);
  path_length_.resize(lanes);
  path_.resize(static_cast<std::size_t>(lanes) * (plan_.iterations + 1));
  rng_.assign(lanes, kernels::BufferedRngStream(0, 0, Feature::kIntensity, 0));
}

void Swarm::run(const SwarmFrame& frame, std::array<MapSpan, 2> pheromone) {
  // v_k depends only on C^m, fixed for the frame: tabulate it for every creation row, from
  // column sums (the summation order of kernels::window_mean).
  for (int m = 0; m < 2; ++m) {
    const MapView c = frame.conspicuity[m];
    for (int z = 0; z <= plan_.creation_rows; ++z) {
      const int row = height_ - 1 - z;
      const kernels::Window rows = kernels::creation_window(c, 0, row, 0, plan_.window_height);
      for (int x = 0; x < width_; ++x) column_sum_[x] = kernels::column_sum(c, x, rows.y0, rows.y1);
      for (int k = 0; k < width_; ++k) {
        const kernels::Window w =
            kernels::creation_window(c, k, row, plan_.window_half_width, plan_.window_height);
        float sum = 0;
        for (int x = w.x0; x <= w.x1; ++x) sum += column_sum_[x];
        creation_mean_[m][static_cast<std::size_t>(z) * width_ + k] =
            sum / static_cast<float>((w.x1 - w.x0 + 1) * (w.y1 - w.y0 + 1));
      }
    }
  }
  for (int round = 0; round < plan_.rounds; round += plan_.batch_size) {
    const int lanes = std::min(plan_.batch_size, plan_.rounds - round);
    walk(frame, Feature::kIntensity, round, lanes, pheromone);
    walk(frame, Feature::kColour, round, lanes, pheromone);
  }
}

void Swarm::walk(const SwarmFrame& frame, Feature feature, int first_round, int lanes,
                 std::array<MapSpan, 2> pheromone) {
  const int m = static_cast<int>(feature);
  const MapView c = frame.conspicuity[m];
  const MapSpan own = pheromone[m], other = pheromone[1 - m];
  const MapView p{own.data, own.width, own.height, own.stride};
  const SwarmPlan::Band band = plan_.band(width_, frame.frame_index);
  const int stride = plan_.iterations + 1;

  // Creation (spec 4.3): every lane sees the pheromone as it was when the batch started.
  for (int lane = 0; lane < lanes; ++lane) {
    const int round = first_round + lane;
    kernels::BufferedRngStream& rng = rng_[lane];
    rng = kernels::BufferedRngStream(plan_.seed, frame.frame_index, feature,
                                     static_cast<std::uint32_t>(round));
    const int z = rng.below(plan_.creation_rows + 1);
    const int row = height_ - 1 - z;
    const float rho = plan_.rho(2 * round + m);
    const float* v = &creation_mean_[m][static_cast<std::size_t>(z) * width_];
    int column = band.first;
    for (int attempt = 1;; ++attempt) {
      const float z1 = rng.uniform();
      const float z2 = rng.uniform();
      column = band.first +
               std::min(static_cast<int>(z2 * static_cast<float>(band.width)), band.width - 1);
      const kernels::Window window =
          kernels::creation_window(p, column, row, plan_.window_half_width, plan_.window_height);
      const float u = kernels::rectangle_max(p, window.x0, window.x1, window.y0, window.y1);
      if (z1 < rho * u + (1 - rho) * v[column] || attempt >= plan_.max_rejections) break;
    }
    x_[lane] = column;
    y_[lane] = row;
    prev_action_[lane] = 2;  // "up", so commit favours going straight at the first step
    alive_[lane] = 1;
    path_sum_[lane] = c.at(column, row);
    path_length_[lane] = 1;
    path_[static_cast<std::size_t>(lane) * stride] = row * width_ + column;
  }

  // Walk (spec 4.4-4.6), all lanes in lock step.
  constexpr float kAhead[kActions] = {0.0f, 0.5f, 1.0f, 0.5f, 0.0f};
  float gamma = plan_.gamma0;
  for (int iteration = 0; iteration < plan_.iterations; ++iteration) {
    for (int lane = 0; lane < lanes; ++lane) {
      if (!alive_[lane]) continue;
      const int x = x_[lane], y = y_[lane], prev = prev_action_[lane];
      float c_field[kActions], p_field[kActions];
      if (kernels::fields_inside(c, x, y, plan_.field_step)) {
        kernels::interior_field_means(c, x, y, plan_.field_step, c_field);
        kernels::interior_field_means(p, x, y, plan_.field_step, p_field);
      } else {
        for (int a = 0; a < kActions; ++a) {
          c_field[a] = kernels::field_mean(c, x, y, plan_.field_step, a);
          p_field[a] = kernels::field_mean(p, x, y, plan_.field_step, a);
        }
      }
      const float c_mean = path_sum_[lane] / static_cast<float>(path_length_[lane]);
      const float boundary = plan_.centre_threshold * c_mean;
      int to_left = plan_.centre_max_scan, to_right = plan_.centre_max_scan;
      for (int d = 1; d <= plan_.centre_max_scan; ++d)
        if (x - d < 0 || c.at(x - d, y) < boundary) {
          to_left = d - 1;
          break;
        }
      for (int d = 1; d <= plan_.centre_max_scan; ++d)
        if (x + d >= width_ || c.at(x + d, y) < boundary) {
          to_right = d - 1;
          break;
        }
      kernels::BufferedRngStream& rng = rng_[lane];
      int best_action = 0;
      float best = -INFINITY;
      for (int a = 0; a < kActions; ++a) {
        const float q = rng.uniform();
        const int dx = kMove[a].dx;
        const float greedy = c_field[a];
        const float track = 1.0f - std::fabs(c_field[a] - c_mean);
        const float centre =
            std::clamp(1.0f - static_cast<float>(std::abs((to_left + dx) - (to_right - dx))) /
                                  static_cast<float>(to_left + to_right + 1),
                       0.0f, 1.0f);
        const float commit = 1.0f - static_cast<float>(std::abs(a - prev)) / 4.0f;
        const float utility = plan_.alpha_greedy * greedy + plan_.alpha_track * track +
                              plan_.alpha_centre * centre + plan_.alpha_ahead * kAhead[a] +
                              plan_.alpha_commit * commit + p_field[a] + gamma * q;
        if (utility > best) {
          best = utility;
          best_action = a;
        }
      }
      // Loop rule: straight back to the previous pixel -> a uniformly random action.
      if ((best_action == 0 && prev == kActions - 1) || (best_action == kActions - 1 && prev == 0))
        best_action = rng.below(kActions);
      const int nx = x + kMove[best_action].dx, ny = y + kMove[best_action].dy;
      if (!c.contains(nx, ny)) {
        alive_[lane] = 0;
        continue;
      }
      x_[lane] = nx;
      y_[lane] = ny;
      prev_action_[lane] = best_action;
      path_sum_[lane] += c.at(nx, ny);
      path_[static_cast<std::size_t>(lane) * stride + path_length_[lane]++] = ny * width_ + nx;
    }
    gamma *= plan_.gamma_decay;
  }

  // Deposit (spec 4.7), lane by lane in p-ant order, over the distinct visited pixels.
  for (int lane = 0; lane < lanes; ++lane) {
    int* path = &path_[static_cast<std::size_t>(lane) * stride];
    if (++stamp_ == 0) {  // wrapped: forget all stamps
      std::fill(visit_stamp_.begin(), visit_stamp_.end(), 0u);
      stamp_ = 1;
    }
    const std::uint32_t stamp = stamp_;
    int distinct = 0;
    float trail_sum = 0;
    for (int i = 0; i < path_length_[lane]; ++i) {
      const int pixel = path[i];
      if (visit_stamp_[pixel] == stamp) continue;
      visit_stamp_[pixel] = stamp;
      path[distinct++] = pixel;  // compact to first-visit order
      trail_sum += frame.backprojection.at(pixel % width_, pixel / width_);
    }
    const float epsilon = plan_.epsilon0 + plan_.beta * (trail_sum / static_cast<float>(distinct));
    const float cross = plan_.upsilon * epsilon;
    for (int i = 0; i < distinct; ++i) {
      const int px = path[i] % width_, py = path[i] / width_;
      own.at(px, py) = std::min(1.0f, own.at(px, py) + epsilon);
      other.at(px, py) = std::min(1.0f, other.at(px, py) + cross);
    }
  }
}

}  // namespace trailswarm
