// The p-ant walk of spec 4.4-4.6 as one SIMD kernel per target: a whole batch of walks per
// call, so the dispatch is paid once per batch rather than once per step.
#pragma once

#include "core/map.hpp"
#include "kernels/philox.hpp"

namespace trailswarm::kernels {

// What a walk needs besides the maps (derived from SwarmConfig by SwarmPlan).
struct WalkParams {
  int iterations, field_step, centre_max_scan;
  float alpha_greedy, alpha_track, alpha_centre, alpha_ahead, alpha_commit;
  float gamma0, gamma_decay, centre_threshold;
};

struct PathPixel {
  int x, y;
};

// Compacts a walked path[0, length) to its distinct pixels in first-visit order and returns how
// many there are. Moves never go down (kMove), so a row's pixels are visited in one run and a
// repeat can only be of a distinct pixel of the current row.
inline int compact_distinct(PathPixel* path, int length) {
  int distinct = 0, row_start = 0;
  for (int i = 0; i < length; ++i) {
    const PathPixel pixel = path[i];
    if (distinct > 0 && pixel.y != path[distinct - 1].y) row_start = distinct;
    bool repeat = false;
    for (int j = row_start; j < distinct; ++j) repeat |= path[j].x == pixel.x;
    if (!repeat) path[distinct++] = pixel;
  }
  return distinct;
}

// A batch of p-ants between creation and deposit, as structure of arrays: p-ant i stands at
// (x[i], y[i]) after action prev_action[i] (0..4, kActions), has visited the path_length[i]
// pixels paths[i * path_stride ...] (repeats included; room for iterations + 1) whose C values
// sum to path_sum[i], and draws from rng[i].
struct AntBatch {
  int count;
  int *x, *y, *prev_action;
  float* path_sum;
  int* path_length;
  PathPixel* paths;
  int path_stride;
  BufferedRngStream* rng;
};

// Advances every p-ant of the batch up to params.iterations steps on conspicuity c, influenced
// by pheromone p; a p-ant stops early when it would leave the map. The p-ants do not interact,
// so they walk one after the other. Bit-identical on every target to the sequential reference
// (pipeline/reference_swarm.cpp), p-ant by p-ant.
void walk_batch(const WalkParams& params, MapView c, MapView p, const AntBatch& batch);

}  // namespace trailswarm::kernels
