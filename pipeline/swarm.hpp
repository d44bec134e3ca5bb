// Stage D: the p-ant swarm that turns the conspicuity maps into pheromone maps (spec section 4).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/config.hpp"
#include "core/map.hpp"
#include "core/rng.hpp"
#include "kernels/philox.hpp"

namespace trailswarm {

// Everything the swarm reads for one frame. Maps are at map size.
struct SwarmFrame {
  std::array<MapView, 2> conspicuity;  // indexed by Feature: C^I, C^C
  MapView backprojection;              // B_t (all zero while h_ref is empty)
  std::uint32_t frame_index = 0;       // frames since reset: RNG key and bootstrap band
};

// Parameters derived once from the Config (pixel sizes, schedules).
struct SwarmPlan {
  SwarmPlan(const Config& config, int map_width, int map_height);

  int rounds, iterations, batch_size;
  int creation_rows;      // z in [0, creation_rows]
  int window_half_width;  // delta_w / 2
  int window_height;      // delta_h
  int max_rejections, field_step, centre_max_scan;
  float rho0, rho_step;  // rho of creation c = rho0 + c * rho_step
  float alpha_greedy, alpha_track, alpha_centre, alpha_ahead, alpha_commit;
  float gamma0, gamma_decay, centre_threshold;
  float epsilon0, beta, upsilon;
  bool bootstrap;  // adaptive model: creation restricted to a growing central band
  float band_initial, band_growth;
  std::uint64_t seed;

  float rho(int creation) const { return rho0 + static_cast<float>(creation) * rho_step; }
  // Candidate columns [first, first + width) for the given frame.
  struct Band {
    int first, width;
  };
  Band band(int map_width, std::uint32_t frame_index) const;
};

// The production swarm: p-ants advanced in structure-of-arrays batches of batch_size lanes.
// Batch size 1 reproduces the sequential order of spec 4.2 exactly (bit-identical to
// reference_swarm); larger batches let the p-ants of one batch miss each other's deposits.
class Swarm {
 public:
  Swarm(const Config& config, int map_width, int map_height);

  // Runs 2n p-ants. The pheromone maps must hold lambda * F~ on entry.
  void run(const SwarmFrame& frame, std::array<MapSpan, 2> pheromone);

 private:
  void walk(const SwarmFrame& frame, Feature feature, int first_round, int lanes,
            std::array<MapSpan, 2> pheromone);

  SwarmPlan plan_;
  int width_, height_;
  std::vector<float> creation_mean_[2];     // v_k for every creation row and column, per feature
  std::vector<float> column_sum_;           // scratch for creation_mean_
  std::vector<std::uint32_t> visit_stamp_;  // per pixel: last p-ant that visited it
  std::uint32_t stamp_ = 0;
  // SoA lane storage (batch_size lanes)
  std::vector<int> x_, y_, prev_action_;
  std::vector<std::uint8_t> alive_;
  std::vector<float> path_sum_;  // sum of C^m over the path so far (track, centre)
  std::vector<int> path_length_;
  std::vector<int> path_;  // lane-major: iterations + 1 pixel indices per lane, repeats included
  std::vector<kernels::BufferedRngStream> rng_;
};

}  // namespace trailswarm
