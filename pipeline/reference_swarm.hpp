// The plain reference swarm: scalar, sequential, written straight from spec section 4 for
// readability. It is the oracle the production swarm (batch size 1) is checked against,
// bit for bit, and the baseline the swarm benchmark compares with.
#pragma once

#include "pipeline/swarm.hpp"

namespace trailswarm {

// Runs the 2n p-ants of one frame in the order of spec 4.2. The pheromone maps must hold
// lambda * F~ on entry.
void reference_swarm(const Config& config, const SwarmFrame& frame,
                     std::array<MapSpan, 2> pheromone);

}  // namespace trailswarm
