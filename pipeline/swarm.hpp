// Stage D: the p-ant swarm that turns the conspicuity maps into pheromone maps (spec section 4).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <trailswarm/config.hpp>

#include "core/map.hpp"
#include "core/rng.hpp"
#include "kernels/philox.hpp"
#include "kernels/walk_kernels.hpp"

namespace trailswarm {

// Everything the swarm reads for one frame. Maps are at map size.
struct SwarmFrame {
  std::array<MapView, 2> conspicuity;  // indexed by Feature: C^I, C^C
  MapView backprojection;              // B_t (all zero while h_ref is empty)
  std::uint32_t frame_index = 0;       // frames since reset: RNG key and bootstrap band
  // Per map column, the row p-ants start z rows above (the lowest row above the ego vehicle; -1
  // for a column the vehicle fills); nullptr: the bottom row, h - 1, everywhere.
  const int* bottom = nullptr;
  // Creation columns [band_first, band_first + band_width) given by the trail model (the
  // trail's bottom span); band_width 0: the bootstrap band (or the whole width).
  int band_first = 0, band_width = 0;
};

// Parameters derived once from the Config (pixel sizes, schedules); the walk's own in WalkParams.
struct SwarmPlan : kernels::WalkParams {
  SwarmPlan(const Config& config, int map_width, int map_height);

  int rounds, batch_size;
  int creation_rows;      // z in [0, creation_rows]
  int window_half_width;  // delta_w / 2
  int window_height;      // delta_h
  int max_rejections;
  float rho0, rho_step;  // rho of creation c = rho0 + c * rho_step
  float epsilon0, beta, upsilon;
  DepositSpan deposit;
  bool bootstrap;  // adaptive model: creation restricted to a growing central band
  float band_initial, band_growth;
  std::uint64_t seed;

  // Never negative (rounding could take a schedule ending at 0 just below), so Eq. 3's threshold
  // grows with u.
  float rho(int creation) const {
    return std::max(0.0f, rho0 + static_cast<float>(creation) * rho_step);
  }
  // The row a p-ant created at column k, z rows above the bottom, starts on; -1 if none.
  static int creation_row(const SwarmFrame& frame, int height, int k, int z) {
    const int bottom = frame.bottom ? frame.bottom[k] : height - 1;
    return bottom >= z ? bottom - z : -1;
  }
  // Candidate columns [first, first + width) for the given frame: the frame's own band, else
  // the bootstrap band of its frame index (adaptive model), else the whole width.
  struct Band {
    int first, width;
  };
  Band band(int map_width, const SwarmFrame& frame) const;
};

// The production swarm: p-ants created, walked and deposited in batches of batch_size. Batch
// size 1 reproduces the sequential order of spec 4.2 exactly (bit-identical to reference_swarm);
// larger batches let the p-ants of one batch miss each other's deposits.
class Swarm {
 public:
  Swarm(const Config& config, int map_width, int map_height);

  // Runs 2n p-ants. The pheromone maps must hold lambda * F~ on entry.
  void run(const SwarmFrame& frame, std::array<MapSpan, 2> pheromone);
  const SwarmPlan& plan() const { return plan_; }

 private:
  void walk(const SwarmFrame& frame, Feature feature, int first_round, int lanes,
            std::array<MapSpan, 2> pheromone);

  SwarmPlan plan_;
  int width_, height_;
  // v_k for every creation row and column, per feature: rows creation_top_.. of the map.
  std::vector<float> creation_mean_[2];
  std::vector<float> column_sum_;             // scratch for creation_mean_
  int creation_top_ = 0;                      // first creation row
  int creation_band_top_ = 0;                 // first row of any creation window
  std::array<float, 2> creation_band_max_{};  // per feature: >= P^m in rows creation_band_top_..
  // The batch, structure of arrays (kernels::AntBatch).
  std::vector<int> x_, y_, prev_action_, path_length_;
  std::vector<float> path_sum_, path_appearance_sum_;
  std::vector<kernels::PathPixel> path_;        // ant-major: iterations + 1 per p-ant of the batch
  std::vector<kernels::PathPixel> hypothesis_;  // deposit: a path's trail-hypothesis pixels
  std::vector<kernels::BufferedRngStream> rng_;
};

}  // namespace trailswarm
