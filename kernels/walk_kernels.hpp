// The p-ant walk of spec 4.4-4.6 as one SIMD kernel per target: a whole batch of walks per
// call, so the dispatch is paid once per batch rather than once per step.
#pragma once

#include <algorithm>

#include <trailswarm/config.hpp>

#include "core/map.hpp"
#include "kernels/philox.hpp"

namespace trailswarm::kernels {

// What a walk needs besides the maps (derived from SwarmConfig by SwarmPlan).
struct WalkParams {
  int iterations, field_step, centre_max_scan;
  float alpha_greedy, alpha_track, alpha_centre, alpha_ahead, alpha_commit, alpha_appearance;
  float gamma0, gamma_decay, centre_threshold;
  CentreBoundary centre_boundary;
};

// A visited pixel and the span [x0, x1] of its row between the centre behaviour's boundaries
// (the p-ant's trail hypothesis; x0 = x1 = x for the last pixel, whose row was not scanned).
struct PathPixel {
  int x, y, x0, x1;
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

// Writes the distinct pixels of the trail hypotheses of path[0, length) to out in the order of a
// scan of each span from x0 to x1, spans in path order (the order the reference deposits in),
// and returns how many there are. Moves never go down, so each row's spans are visited in one
// run, each holds its pixel and the next pixel is a neighbour: the spans seen so far in a row
// cover one interval [covered0, covered1].
inline int hypothesis_pixels(const PathPixel* path, int length, PathPixel* out) {
  int count = 0, covered0 = 0, covered1 = -1;
  for (int i = 0; i < length; ++i) {
    const PathPixel& p = path[i];
    if (i == 0 || p.y != path[i - 1].y) covered1 = covered0 - 1;  // a new row: nothing covered
    for (int x = p.x0; x <= p.x1; ++x)
      if (x < covered0 || x > covered1) out[count++] = {x, p.y, x, x};
    if (covered1 < covered0) {
      covered0 = p.x0;
      covered1 = p.x1;
    } else {
      covered0 = std::min(covered0, p.x0);
      covered1 = std::max(covered1, p.x1);
    }
  }
  return count;
}

// A batch of p-ants between creation and deposit, as structure of arrays: p-ant i stands at
// (x[i], y[i]) after action prev_action[i] (0..4, kActions), has visited the path_length[i]
// pixels paths[i * path_stride ...] (repeats included; room for iterations + 1) whose C and B
// values sum to path_sum[i] and path_appearance_sum[i], and draws from rng[i]. A p-ant with
// path_length 0 was not created and does not walk.
struct AntBatch {
  int count;
  int *x, *y, *prev_action;
  float *path_sum, *path_appearance_sum;
  int* path_length;
  PathPixel* paths;
  int path_stride;
  BufferedRngStream* rng;
};

// The maps a walk reads: conspicuity C^m, pheromone P^m and the back-projection B.
struct WalkMaps {
  MapView c, p, b;
};

// Advances every p-ant of the batch up to params.iterations steps on conspicuity c, influenced
// by pheromone p (and B, for the appearance behaviour and boundary); a p-ant stops early when it
// would leave the map. The p-ants do not interact, so they walk one after the other.
// Bit-identical on every target to the sequential reference (pipeline/reference_swarm.cpp),
// p-ant by p-ant.
void walk_batch(const WalkParams& params, const WalkMaps& maps, const AntBatch& batch);

}  // namespace trailswarm::kernels
