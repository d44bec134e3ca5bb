#include "pipeline/swarm.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/map_kernels.hpp"
#include "kernels/receptive_field.hpp"

namespace trailswarm {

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
  alpha_appearance = config.adaptive() ? s.alpha_appearance : 0.0f;
  gamma0 = s.gamma0;
  gamma_decay = s.gamma_decay;
  centre_threshold = s.centre_threshold;
  centre_boundary = s.centre_boundary;
  epsilon0 = s.epsilon0;
  beta = config.adaptive() ? s.beta : 0.0f;
  upsilon = s.upsilon;
  deposit = s.deposit;
  bootstrap = config.adaptive();
  band_initial = config.bootstrap.band_initial;
  band_growth = config.bootstrap.band_growth;
  seed = static_cast<std::uint64_t>(config.seed);
}

SwarmPlan::Band SwarmPlan::band(int map_width, const SwarmFrame& frame) const {
  if (frame.band_width > 0) return {frame.band_first, frame.band_width};
  if (!bootstrap) return {0, map_width};
  const std::uint32_t frame_index = frame.frame_index;
  const double fraction =
      std::min(1.0, static_cast<double>(band_initial) +
                        static_cast<double>(band_growth) * static_cast<double>(frame_index));
  const int width = std::clamp(static_cast<int>(std::lround(fraction * map_width)), 1, map_width);
  return {(map_width - width) / 2, width};
}

Swarm::Swarm(const Config& config, int map_width, int map_height)
    : plan_(config, map_width, map_height), width_(map_width), height_(map_height) {
  const int lanes = plan_.batch_size;
  for (auto& table : creation_mean_) table.resize(static_cast<std::size_t>(map_height) * map_width);
  column_sum_.resize(map_width);
  for (auto* lane_values : {&x_, &y_, &prev_action_, &path_length_}) lane_values->resize(lanes);
  path_sum_.resize(lanes);
  path_appearance_sum_.resize(lanes);
  path_.resize(static_cast<std::size_t>(lanes) * (plan_.iterations + 1));
  if (plan_.deposit == DepositSpan::kHypothesis)  // a span per path pixel, at most
    hypothesis_.resize(static_cast<std::size_t>(plan_.iterations + 1) *
                       (2 * std::min(plan_.centre_max_scan, map_width) + 1));
  rng_.assign(lanes, kernels::BufferedRngStream(0, 0, Feature::kIntensity, 0));
}

void Swarm::run(const SwarmFrame& frame, std::array<MapSpan, 2> pheromone) {
  // The rows p-ants may start on: creation_rows above the lowest free row of some column.
  int lowest = -1, highest = height_;
  for (int k = 0; k < width_; ++k) {
    const int bottom = SwarmPlan::creation_row(frame, height_, k, 0);
    if (bottom < 0) continue;
    lowest = std::max(lowest, bottom);
    highest = std::min(highest, bottom);
  }
  creation_top_ = std::max(0, highest - plan_.creation_rows);
  creation_band_top_ = std::max(0, creation_top_ - plan_.window_height);
  for (int m = 0; m < 2; ++m) {
    // v_k depends only on C^m, fixed for the frame: tabulate it for every creation row.
    const MapView c = frame.conspicuity[m];
    for (int row = creation_top_; row <= lowest; ++row) {
      const kernels::Window rows = kernels::creation_window(c, 0, row, 0, plan_.window_height);
      kernels::window_means(
          c, rows.y0, rows.y1, plan_.window_half_width, column_sum_.data(),
          &creation_mean_[m][static_cast<std::size_t>(row - creation_top_) * width_]);
    }
    // An upper bound of the pheromone over every creation window, kept up by the deposits.
    creation_band_max_[m] =
        kernels::rectangle_max(pheromone[m], 0, width_ - 1, creation_band_top_, height_ - 1);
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
  const MapView p = own;
  const SwarmPlan::Band band = plan_.band(width_, frame);
  const int stride = plan_.iterations + 1;

  // Creation (spec 4.3): every lane sees the pheromone as it was when the batch started.
  for (int lane = 0; lane < lanes; ++lane) {
    const int round = first_round + lane;
    kernels::BufferedRngStream& rng = rng_[lane];
    rng.restart(
        StreamKey(plan_.seed, frame.frame_index, feature, static_cast<std::uint32_t>(round)));
    const int z = rng.below(plan_.creation_rows + 1);
    const float rho = plan_.rho(2 * round + m);
    int column = band.first, row = -1;
    for (int attempt = 1;; ++attempt) {
      const float z1 = rng.uniform();
      const float z2 = rng.uniform();
      column = band.first +
               std::min(static_cast<int>(z2 * static_cast<float>(band.width)), band.width - 1);
      row = SwarmPlan::creation_row(frame, height_, column, z);
      if (row < 0) {  // the vehicle fills the column
        if (attempt >= plan_.max_rejections) break;
        continue;
      }
      const float v =
          creation_mean_[m][static_cast<std::size_t>(row - creation_top_) * width_ + column];
      // Eq. 3's threshold rho u + (1 - rho) v rounds monotonically in u >= 0 (rho >= 0), so a z1
      // below its value at u = 0 accepts without the window max...
      const float conspicuity_part = (1 - rho) * v;
      if (z1 < conspicuity_part || attempt >= plan_.max_rejections) break;
      // Likewise a z1 at or above its value at the bound of u rejects without the window max.
      if (z1 >= rho * creation_band_max_[m] + conspicuity_part) continue;
      const kernels::Window window =
          kernels::creation_window(p, column, row, plan_.window_half_width, plan_.window_height);
      const float u = kernels::rectangle_max(p, window.x0, window.x1, window.y0, window.y1);
      if (z1 < rho * u + conspicuity_part) break;
    }
    path_length_[lane] = 0;
    if (row < 0) continue;  // no free column drawn: no p-ant
    x_[lane] = column;
    y_[lane] = row;
    prev_action_[lane] = 2;  // "up", so commit favours going straight at the first step
    path_sum_[lane] = c.at(column, row);
    path_appearance_sum_[lane] = frame.backprojection.at(column, row);
    path_length_[lane] = 1;
    path_[static_cast<std::size_t>(lane) * stride] = {column, row, column, column};
  }

  // Walk (spec 4.4-4.6): the p-ants of a batch do not interact until they deposit.
  kernels::walk_batch(
      plan_, {c, p, frame.backprojection},
      {lanes, x_.data(), y_.data(), prev_action_.data(), path_sum_.data(),
       path_appearance_sum_.data(), path_length_.data(), path_.data(), stride, rng_.data()});

  // Deposit (spec 4.7), lane by lane in p-ant order, over the distinct visited pixels.
  for (int lane = 0; lane < lanes; ++lane) {
    if (path_length_[lane] == 0) continue;
    kernels::PathPixel* path = &path_[static_cast<std::size_t>(lane) * stride];
    const int distinct =
        plan_.deposit == DepositSpan::kPath
            ? kernels::compact_distinct(path, path_length_[lane])
            : kernels::hypothesis_pixels(path, path_length_[lane], hypothesis_.data());
    if (plan_.deposit == DepositSpan::kHypothesis) path = hypothesis_.data();
    float trail_sum = 0;
    for (int i = 0; i < distinct; ++i) trail_sum += frame.backprojection.at(path[i].x, path[i].y);
    const float epsilon = plan_.epsilon0 + plan_.beta * (trail_sum / static_cast<float>(distinct));
    const float cross = plan_.upsilon * epsilon;
    float own_band_max = creation_band_max_[m], other_band_max = creation_band_max_[1 - m];
    for (int i = 0; i < distinct; ++i) {
      float& own_pixel = own.at(path[i].x, path[i].y);
      float& other_pixel = other.at(path[i].x, path[i].y);
      own_pixel = std::min(1.0f, own_pixel + epsilon);
      other_pixel = std::min(1.0f, other_pixel + cross);
      if (path[i].y >= creation_band_top_) {
        own_band_max = std::max(own_band_max, own_pixel);
        other_band_max = std::max(other_band_max, other_pixel);
      }
    }
    creation_band_max_[m] = own_band_max;
    creation_band_max_[1 - m] = other_band_max;
  }
}

}  // namespace trailswarm
