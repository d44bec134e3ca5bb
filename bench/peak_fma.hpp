// The arithmetic yardstick of bench/bench_kernels.cpp: fused multiply-adds on the dispatched SIMD
// target, in enough independent chains that the FMA units, not their latency, set the rate.
#pragma once

namespace trailswarm::bench {

// Runs `repeats` rounds of FMAs over the chains and returns the floating-point operations done
// (2 per lane per FMA); *sink receives a value that depends on every one of them.
double peak_fma(int repeats, float* sink);

}  // namespace trailswarm::bench
