// The p-ant walk of spec 4.4-4.6 as one SIMD kernel per target: a whole walk per call, so the
// dispatch is paid once per p-ant rather than once per step.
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

// A p-ant between creation and deposit. path holds the path_length pixels visited, repeats
// included, and room for iterations + 1.
struct AntState {
  int x, y, prev_action;  // prev_action 0..4 (kActions)
  float path_sum;         // sum of C over the path so far
  int path_length;
  PathPixel* path;
};

// Advances the p-ant up to params.iterations steps on conspicuity c, influenced by pheromone p,
// drawing from rng; it stops early when it would leave the map. Bit-identical on every target
// to the sequential reference (pipeline/reference_swarm.cpp).
void walk_ant(const WalkParams& params, MapView c, MapView p, AntState& ant,
              BufferedRngStream& rng);

}  // namespace trailswarm::kernels
