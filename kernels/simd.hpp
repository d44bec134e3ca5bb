// Which SIMD target the Highway kernels dispatch to. By default the best one the CPU supports;
// TRAILSWARM_SIMD=scalar in the environment (read by apply_simd_environment(), which the CLI
// calls) or force_target() pins one, e.g. to profile or to compare targets. Results are
// bit-identical on every target (tests/test_simd.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trailswarm::simd {

struct Target {
  std::int64_t bits;  // a single HWY_* target bit
  std::string name;   // "AVX2", "EMU128", ...
};

// Targets compiled into this build and supported by this CPU, best first (whatever is forced).
std::vector<Target> available_targets();
// The target the kernels dispatch to now.
Target active_target();
// Restricts dispatch to one target (bits from available_targets()); 0 restores the default.
void force_target(std::int64_t bits);
// The portable scalar fallback target.
Target scalar_target();
// Applies TRAILSWARM_SIMD (unset/"auto": best; "scalar"; or a target name such as "AVX2").
// Throws std::invalid_argument for an unknown or unsupported name.
void apply_simd_environment();

}  // namespace trailswarm::simd
